#pragma once
// One sample of a planned path: what every planner returns (core/plan_result.hpp), Reeds-Shepp
// paths are sampled into, and the evaluation measures.
#include "parkbench/core/pose.hpp"

namespace parkbench {

//! One sample of a planned path: rear-axle pose, steering and driving direction.
struct PathPoint {
  Pose pose{};
  double steer_rad{0.0};  //!< [rad]
  int direction{1};       //!< +1 forward, -1 reverse (of the motion that reached this point)
};

}  // namespace parkbench
