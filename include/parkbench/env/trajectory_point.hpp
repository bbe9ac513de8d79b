#pragma once
// The trajectory ParkingEnv records: one sample per primitive step.
#include "parkbench/core/bicycle_model.hpp"

namespace parkbench {

//! One recorded sample of the episode's trajectory.
struct TrajectoryPoint {
  VehicleState state{};
  int direction{0};  //!< sign of the motion that led here: +1, -1, or 0 (start / steer only)
};

}  // namespace parkbench
