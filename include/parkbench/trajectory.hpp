#pragma once
// Module trajectory in one include: from a path to a drive: smoothing, speed profiles, tracking.
#include "parkbench/trajectory/motion_limits.hpp"
#include "parkbench/trajectory/smoother.hpp"
#include "parkbench/trajectory/speed_profile.hpp"
#include "parkbench/trajectory/tracked_evaluation.hpp"
#include "parkbench/trajectory/tracker.hpp"
#include "parkbench/trajectory/trajectory.hpp"
#include "parkbench/trajectory/trajectory_config_json.hpp"
#include "parkbench/trajectory/trajectory_io.hpp"
#include "parkbench/trajectory/trajectory_plots.hpp"
