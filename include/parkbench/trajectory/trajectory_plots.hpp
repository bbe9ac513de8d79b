#pragma once
// Speed and curvature of a trajectory over time, as SVG line plots (render/line_plot.hpp), to
// show beside the path picture: gear changes are marked.
#include <string>

#include "parkbench/trajectory/trajectory.hpp"

namespace parkbench::trajectory {

//! Signed speed and acceleration against time, a marker at each gear change.
std::string speed_plot_svg(const Trajectory& trajectory, const std::string& title = "");
//! Curvature and steering angle against time, a marker at each gear change.
std::string curvature_plot_svg(const Trajectory& trajectory, const std::string& title = "");

}  // namespace parkbench::trajectory
