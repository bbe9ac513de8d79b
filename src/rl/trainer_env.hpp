#pragma once
// The env one Trainer slot steps (a ParkingEnv at a curriculum stage, in chunks), shared by the
// two halves of the Trainer (trainer.cpp, trainer_state.cpp); private to src/rl/.
#include <memory>

#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/curriculum_spawn.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/rl/trainer.hpp"

namespace parkbench::rl::detail {

inline std::unique_ptr<Environment> make_env(const WorldSet& worlds, const TrainConfig& config,
                                             int stage, const CurriculumConfig& curriculum) {
  auto env = std::make_unique<ParkingEnv>(worlds, config.env);
  apply_curriculum_stage(*env, curriculum, stage);
  return std::make_unique<ActionChunking>(std::move(env), config.chunking);
}

}  // namespace parkbench::rl::detail
