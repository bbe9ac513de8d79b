#pragma once
// Where a curriculum stage starts an episode: rolled out of the target slot with the bicycle
// model (Algorithm 1's RolloutFromTarget), part-way along an expert demonstration, or at the
// logged start; and the StartSampler that puts a stage into a ParkingEnv.
#include <memory>
#include <string>
#include <vector>

#include "parkbench/env/curriculum_config.hpp"
#include "parkbench/env/parking_env.hpp"

namespace parkbench {

class VectorEnv;

//! Diagnostics of one spawn (for tests and statistics).
struct SpawnInfo {
  int attempts{0};           //!< rollout attempts used
  bool fallback{false};      //!< no attempt hit the distance range: closest valid pose used
  bool heading_kept{false};  //!< SampledHeading found no free heading: rollout heading kept
  double distance_m{0.0};    //!< achieved rear-axle distance from the target [m]
};

//! RolloutFromTarget of Algorithm 1: starts at the target with zero steering and drives out with
//! piecewise-constant random steering (first segment forward: the slot is entered in reverse),
//! checking every step against the world's collision checker and bounds; blocked steps are not
//! taken and start a new segment. Stops once the distance reaches one drawn in the stage range.
//! The result is collision-free and in bounds by construction, with zero steering.
//! LoggedStart returns the scenario's start. Never throws; uses only `rng` for randomness.
VehicleState rollout_from_target(const World& world, const CurriculumStage& stage,
                                 const RolloutConfig& config, Rng& rng, SpawnInfo* info = nullptr);

//! For StartMode::Demonstration: per scenario (index into the env's WorldSet), the state
//! sequences of its demonstrations, each from its start to the state before the goal step.
using DemonstrationStates = std::vector<std::vector<std::vector<VehicleState>>>;

//! A Demonstration-mode start: a demonstration of `scenario_index` drawn uniformly, then a state
//! on it with share s ~ U[stage.min_share, stage.max_share] of its steps left to drive. Falls
//! back to rollout_from_target (as RolloutHeading) when `demos` has none for the scenario.
VehicleState demonstration_start(const World& world, int scenario_index,
                                 const CurriculumStage& stage, const RolloutConfig& config,
                                 const DemonstrationStates* demos, Rng& rng);

//! A StartSampler (for ParkingEnv::set_start_sampler) spawning as stage `stage` (1-based),
//! with the config's replay fraction; `demos` serves Demonstration stages. Stateless: safe to
//! share between envs and threads.
StartSampler make_start_sampler(const CurriculumConfig& config, int stage,
                                std::shared_ptr<const DemonstrationStates> demos = nullptr);

//! Sets env's start sampler and max_episode_steps for `stage` (1-based). The sampler acts from
//! the next reset on, the step limit at once.
void apply_curriculum_stage(ParkingEnv& env, const CurriculumConfig& config, int stage,
                            std::shared_ptr<const DemonstrationStates> demos = nullptr);

//! The ParkingEnv inside `env` (itself, or under ActionChunking wrappers), or nullptr.
ParkingEnv* find_parking_env(Environment& env);
//! The ParkingEnv inside env `i` of `envs`, for a curriculum's apply(); throws parkbench::Error
//! naming `caller` when that env is neither a ParkingEnv nor a wrapper around one.
ParkingEnv& parking_env_at(VectorEnv& envs, int i, const std::string& caller);

}  // namespace parkbench
