#pragma once
// N environments stepped in lock-step on a small thread pool, with Gymnasium-style
// "same-step" auto-reset (docs/training_envs.md gives the exact semantics).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "parkbench/env/environment.hpp"
#include "parkbench/env/thread_pool.hpp"

namespace parkbench {

struct VectorEnvConfig {
  int num_envs{8};     //!< N environments
  int num_threads{1};  //!< threads that step them, caller included; 1 = inline
  //! false: the envs step with Environment::step_unobserved, so result(i).observation is stale
  //! unless done(i) (final_observation(i) and the reset's observation are always right). For
  //! callers that need no observation, e.g. scripted rollouts and the binding's speed mode.
  bool observe{true};
  //! Global index of env 0, for a VectorEnv that is one rank's share of a larger set
  //! (docs/cluster.md): env i is seeded, and reports episodes, as env first_env_index + i.
  int first_env_index{0};
  void validate() const;
};

//! Summary of one finished episode, handed to the episode callback.
struct EpisodeStats {
  int env_index{0};
  bool success{false};  //!< ended at the goal
  Outcome outcome{Outcome::Running};
  double episode_return{0.0};  //!< undiscounted sum of rewards
  int length{0};               //!< primitive steps (the final info's `steps`)
  int decisions{0};            //!< VectorEnv::step calls (agent actions) in the episode
  int pivots{0};               //!< direction changes
  double path_length_m{0.0};   //!< [m]
  int scenario_index{0};
};

//! Builds environment `index` (0-based). Called N times, in index order, on the caller's thread.
using EnvFactory = std::function<std::unique_ptr<Environment>(int index)>;
//! Called once per finished episode, on the caller's thread, in env-index order within a step.
using EpisodeCallback = std::function<void(const EpisodeStats& stats, const StepInfo& final_info)>;

//! Seed of env `index` for VectorEnv::reset(seed): a splitmix64 hash of (seed, index).
std::uint64_t derive_env_seed(std::uint64_t seed, int index);

//! Same-step auto-reset: when env i's step ends its episode (terminated or truncated), the
//! ending step's observation and info are moved to final_observation(i) / final_info(i), the
//! env is reset at once (without a seed: its RNG stream continues), and result(i) then holds
//! the reset's observation and info together with the ending step's reward, terminated and
//! truncated. So result(i).terminated || truncated means "the observation in result(i) is the
//! first of a new episode; the transition ended in final_observation(i)".
//!
//! Determinism: each env owns its state and RNG, callbacks run on the caller in index order,
//! so all results are bit-identical for a given seed whatever the thread count.
class VectorEnv {
public:
  //! Builds the envs with `factory`; all must share the first one's observation and action
  //! spaces (else parkbench::Error). Does not reset them: call reset() first.
  VectorEnv(const EnvFactory& factory, const VectorEnvConfig& config);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  int first_env_index() const { return first_env_index_; }
  int num_threads() const { return pool_.num_threads(); }
  ObservationSpace observation_space() const { return observation_space_; }  //!< of one env
  ActionSpace action_space() const { return action_space_; }                 //!< of one env

  //! Resets every env; with a seed, env i is reseeded with derive_env_seed(seed, first + i).
  void reset(std::optional<std::uint64_t> seed = std::nullopt);
  //! Steps every env: `actions` holds num_envs * action_space().heads integers, env-major.
  //! Hot path: no allocation (beyond what an env or the callback does itself).
  void step(const int* actions);

  const StepResult& result(int i) const { return results_[static_cast<std::size_t>(i)]; }
  //! Did env i's episode end at the last step (then result(i) is already the reset's)?
  bool done(int i) const { return done_[static_cast<std::size_t>(i)] != 0; }
  //! The ending step's observation / info; meaningful only while done(i).
  const Observation& final_observation(int i) const {
    return final_observations_[static_cast<std::size_t>(i)];
  }
  const StepInfo& final_info(int i) const { return final_infos_[static_cast<std::size_t>(i)]; }

  // Batched views for a learner: one entry per env, valid until the next step/reset.
  const double* rewards() const { return rewards_.data(); }
  const std::uint8_t* terminated() const { return terminated_.data(); }
  const std::uint8_t* truncated() const { return truncated_.data(); }
  //! Copies result(i).observation of every env into row-major batches: ego [N x ego_dim],
  //! points [N x max_points * point_dim], mask [N x max_points]. A null pointer skips that part.
  void gather_observations(float* ego, float* points, float* mask) const;

  void set_episode_callback(EpisodeCallback callback) { callback_ = std::move(callback); }
  //! Total primitive steps executed since construction (sum of info.primitive_steps).
  std::int64_t env_steps() const { return env_steps_; }
  //! Finished episodes since construction.
  std::int64_t episodes() const { return episodes_; }

  //! Direct access, e.g. to change a curriculum stage between steps (not during one).
  Environment& env(int i) { return *envs_[static_cast<std::size_t>(i)]; }
  const Environment& env(int i) const { return *envs_[static_cast<std::size_t>(i)]; }

private:
  void step_one(int i);
  void reset_one(int i);

  std::vector<std::unique_ptr<Environment>> envs_;
  ThreadPool pool_;
  bool observe_{true};
  int first_env_index_{0};
  ObservationSpace observation_space_{};
  ActionSpace action_space_{};
  std::vector<StepResult> results_;
  std::vector<Observation> final_observations_;
  std::vector<StepInfo> final_infos_;
  std::vector<double> rewards_;
  std::vector<std::uint8_t> terminated_, truncated_, done_;
  std::vector<double> returns_;         // running episode return per env
  std::vector<int> decisions_;          // running step() count per env
  std::vector<int> primitive_steps_;    // primitive steps of the last step, per env
  std::vector<EpisodeStats> finished_;  // per env, filled when done(i)
  std::vector<std::uint64_t> seeds_;    // per env seed of the pending reset
  std::vector<std::uint8_t> has_seed_;
  const int* actions_{nullptr};
  EpisodeCallback callback_;
  std::int64_t env_steps_{0};
  std::int64_t episodes_{0};
};

}  // namespace parkbench
