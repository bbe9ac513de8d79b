#pragma once
// Optional overrides for one Environment::reset (Gymnasium's `options`).
#include <optional>

#include "parkbench/core/pose.hpp"

namespace parkbench {

//! Optional overrides for one reset (Gym's `options`).
struct ResetOptions {
  std::optional<int> scenario_index;      //!< which scenario; default: drawn from the env's RNG
  std::optional<Pose> start;              //!< start pose; default: the start sampler's choice
  std::optional<double> start_steer_rad;  //!< initial steering; default 0
};

}  // namespace parkbench
