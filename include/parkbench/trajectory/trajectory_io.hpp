#pragma once
// Writing a trajectory (trajectory/trajectory.hpp) as CSV and JSON, atomically.
#include <filesystem>
#include <string>

#include "parkbench/trajectory/trajectory.hpp"

namespace parkbench::trajectory {

//! Header "t_s,x_m,y_m,yaw_rad,v_mps,a_mps2,steer_rad,gear", one line per sample.
std::string trajectory_to_csv(const Trajectory& trajectory);
//! {"duration_s", "segments": [{"gear", "outcome", "length_m", "start_s", "stop_s",
//!  "cruise_mps"}], "points": [{"t_s", "x_m", "y_m", "yaw_rad", "v_mps", "a_mps2", "steer_rad",
//!  "gear"}]}
std::string trajectory_to_json(const Trajectory& trajectory);
//! Written via a temp file and a rename; throw parkbench::Error naming the path.
void save_trajectory_csv(const Trajectory& trajectory, const std::filesystem::path& file);
void save_trajectory_json(const Trajectory& trajectory, const std::filesystem::path& file);

}  // namespace parkbench::trajectory
