#pragma once
// PPO's rollout storage (SB3 RolloutBuffer): n_steps transitions of n_envs environments,
// time-major, plus the GAE advantages and returns computed once the rollout is complete.
#include <cstdint>
#include <vector>

#include "parkbench/core/rng.hpp"
#include "parkbench/env/environment.hpp"
#include "parkbench/rl/network_config.hpp"
#include "parkbench/rl/observation_batch.hpp"

namespace parkbench::rl {

//! One minibatch gathered from the buffer, contiguous, in the layout ppo_loss() reads.
struct Minibatch {
  ObservationBatch observations;
  std::vector<int> actions;          //!< size * heads
  std::vector<float> old_log_probs;  //!< size
  std::vector<float> old_values;     //!< size
  std::vector<float> advantages;     //!< size (raw; the update normalises them)
  std::vector<float> returns;        //!< size
  std::vector<std::uint8_t> masks;   //!< size * heads * choices with action masks, else empty
  int size() const { return static_cast<int>(old_log_probs.size()); }
};

class RolloutBuffer {
public:
  //! `config` gives the observation and action sizes; `masked`: it also stores each transition's
  //! action masks (heads * choices bytes). Allocates everything once.
  RolloutBuffer(const NetworkConfig& config, int n_steps, int n_envs, bool masked = false);

  int n_steps() const { return n_steps_; }
  int n_envs() const { return n_envs_; }
  int capacity() const { return n_steps_ * n_envs_; }
  bool masked() const { return masked_; }
  int size() const { return pos_ * n_envs_; }
  bool full() const { return pos_ == n_steps_; }
  //! Starts a new rollout (keeps the storage).
  void reset() { pos_ = 0; }

  //! Stores the observation of env `e` at the current step (no allocation).
  void set_observation(int env, const Observation& observation);
  //! Stores what the policy did and what followed for env `e` at the current step. `reward`
  //! already includes the truncation bootstrap gamma * V(terminal observation). `masks`
  //! (heads * choices bytes) is read when the buffer is masked.
  void set_transition(int env, const int* actions, float log_prob, float value, float reward,
                      bool done, const std::uint8_t* masks = nullptr);
  //! Adds `delta` to the reward stored for env `env` at step `step` (the truncation bootstrap,
  //! added once the rollout is complete).
  void add_reward(int step, int env, float delta) {
    rewards_[static_cast<std::size_t>(step * n_envs_ + env)] += delta;
  }
  //! Advances to the next step once every env's entries are set.
  void advance() { ++pos_; }

  //! GAE over the full buffer (see gae.hpp); `last_values` has n_envs entries.
  void compute_returns_and_advantages(const float* last_values, double gamma, double gae_lambda);

  //! Every stored field, for another rank (same n_steps and config): time-major, field by field.
  void pack(std::vector<std::uint8_t>& bytes) const;
  //! Fills this buffer (full, advantages included) from pack()'s output of a same-shaped buffer.
  //! Throws parkbench::Error if the byte count does not fit.
  void unpack(const std::uint8_t* bytes, std::size_t size);
  //! Copies every step of `part` (same n_steps, full) into envs [first_env, first_env +
  //! part.n_envs()) and marks this buffer full: one rank's envs into the global rollout.
  void copy_envs_from(const RolloutBuffer& part, int first_env);

  //! A uniformly random permutation of [0, capacity) from `rng` (Fisher-Yates).
  void shuffled_indices(Rng& rng, std::vector<int>& indices) const;
  //! Copies the transitions `indices[begin, begin + count)` into `out` (allocates on growth only).
  void gather(const std::vector<int>& indices, int begin, int count, Minibatch& out) const;

  // Read access, index i = t * n_envs + e.
  const ObservationBatch& observations() const { return observations_; }
  const std::vector<int>& actions() const { return actions_; }
  const std::vector<float>& log_probs() const { return log_probs_; }
  const std::vector<float>& values() const { return values_; }
  const std::vector<float>& rewards() const { return rewards_; }
  const std::vector<std::uint8_t>& dones() const { return dones_; }
  const std::vector<float>& advantages() const { return advantages_; }
  const std::vector<float>& returns() const { return returns_; }
  const std::vector<std::uint8_t>& masks() const { return masks_; }  //!< empty unless masked

private:
  //! f(data, bytes) for each stored array of `self` (this buffer, const or not), in the one order
  //! that pack() and unpack() share.
  template <class Self, class F>
  static void for_each_array(Self& self, F&& f);

  NetworkConfig config_;
  int n_steps_, n_envs_, heads_, row_;
  bool masked_;
  int pos_{0};
  ObservationBatch observations_;
  std::vector<int> actions_;
  std::vector<float> log_probs_, values_, rewards_, advantages_, returns_;
  std::vector<std::uint8_t> dones_;
  std::vector<std::uint8_t> masks_;
};

}  // namespace parkbench::rl
