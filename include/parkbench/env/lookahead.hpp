#pragma once
// Look-ahead through ParkingEnv::simulate(): the state one step reads and changes, and what the
// step did.
#include "parkbench/core/bicycle_model.hpp"
#include "parkbench/env/outcome.hpp"

namespace parkbench {

//! The part of ParkingEnv's state that one step reads and changes, for look-ahead:
//! ParkingEnv::simulate() advances a copy by the env's own rules and leaves the env alone.
struct LookaheadState {
  VehicleState vehicle{};
  int last_direction{0};  //!< sign of the last non-zero displacement (0: none yet)
  int steps{0};           //!< primitive steps taken in the episode
};

//! What one simulated step did.
struct LookaheadStep {
  Outcome outcome{Outcome::Running};  //!< Truncated once the step limit is reached
  bool direction_change{false};
};

}  // namespace parkbench
