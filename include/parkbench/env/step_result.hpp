#pragma once
// What Environment::reset and step return: Gymnasium's (observation, reward, terminated,
// truncated, info), with the info dict typed.
#include "parkbench/env/observation.hpp"
#include "parkbench/env/outcome.hpp"

namespace parkbench {

//! Per-step diagnostics (Gym's info dict, typed).
struct StepInfo {
  Outcome outcome{Outcome::Running};
  bool direction_change{false};   //!< this step's motion sign differs from the last non-zero one
  bool idle{false};               //!< this step changed neither pose nor steering
  int steps{0};                   //!< primitive steps taken in this episode
  int primitive_steps{0};         //!< primitive steps executed by this call (chunking: up to h)
  double path_length_m{0.0};      //!< distance travelled in this episode [m]
  int pivots{0};                  //!< direction changes in this episode
  double position_error_m{0.0};   //!< geometric-centre distance to the target's [m]
  double heading_error_rad{0.0};  //!< |heading - target heading| [rad]
  int scenario_index{0};          //!< which scenario of the env's set this episode uses
};

//! Gymnasium's (observation, reward, terminated, truncated, info).
struct StepResult {
  Observation observation;
  double reward{0.0};
  bool terminated{false};  //!< goal, collision or out of bounds
  bool truncated{false};   //!< episode step limit reached
  StepInfo info{};
};

}  // namespace parkbench
