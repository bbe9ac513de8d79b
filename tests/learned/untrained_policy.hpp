#pragma once
// A freshly initialised policy (default network, h = 4 chunking) for planner tests that need a
// policy but not a good one.
#include <cstdint>

#include "parkbench/rl/trainer.hpp"

namespace parkbench::test {

inline rl::Checkpoint untrained_policy(const Scenario& scenario, std::uint64_t seed) {
  rl::TrainConfig c;
  c.num_envs = 1;
  c.num_threads = 1;
  c.seed = seed;
  rl::Trainer trainer(c, make_worlds({scenario}, c.env));
  return trainer.export_policy();
}

}  // namespace parkbench::test
