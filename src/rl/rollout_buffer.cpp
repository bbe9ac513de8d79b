#include "parkbench/rl/rollout_buffer.hpp"

#include <algorithm>
#include <string>

#include "parkbench/error.hpp"
#include "parkbench/rl/gae.hpp"

namespace parkbench::rl {

RolloutBuffer::RolloutBuffer(const NetworkConfig& config, int n_steps, int n_envs)
    : config_(config), n_steps_(n_steps), n_envs_(n_envs), heads_(config.action_heads) {
  if (n_steps <= 0)
    throw Error(parkbench::detail::field_message("RolloutBuffer", "n_steps", n_steps, "must be > 0"));
  if (n_envs <= 0)
    throw Error(parkbench::detail::field_message("RolloutBuffer", "n_envs", n_envs, "must be > 0"));
  const auto total = static_cast<std::size_t>(capacity());
  observations_.resize(config, capacity());
  actions_.assign(total * static_cast<std::size_t>(heads_), 0);
  log_probs_.assign(total, 0.0f);
  values_.assign(total, 0.0f);
  rewards_.assign(total, 0.0f);
  advantages_.assign(total, 0.0f);
  returns_.assign(total, 0.0f);
  dones_.assign(total, 0);
}

void RolloutBuffer::set_observation(int env, const Observation& observation) {
  observations_.set(pos_ * n_envs_ + env, observation);
}

void RolloutBuffer::set_transition(int env, const int* actions, float log_prob, float value,
                                   float reward, bool done) {
  const int i = pos_ * n_envs_ + env;
  std::copy(actions, actions + heads_, actions_.begin() + static_cast<long>(i) * heads_);
  log_probs_[static_cast<std::size_t>(i)] = log_prob;
  values_[static_cast<std::size_t>(i)] = value;
  rewards_[static_cast<std::size_t>(i)] = reward;
  dones_[static_cast<std::size_t>(i)] = done ? 1 : 0;
}

void RolloutBuffer::compute_returns_and_advantages(const float* last_values, double gamma,
                                                   double gae_lambda) {
  GaeInput in;
  in.n_steps = pos_;
  in.n_envs = n_envs_;
  in.rewards = rewards_.data();
  in.values = values_.data();
  in.dones = dones_.data();
  in.last_values = last_values;
  compute_gae(in, gamma, gae_lambda, advantages_.data(), returns_.data());
}

void RolloutBuffer::shuffled_indices(Rng& rng, std::vector<int>& indices) const {
  const int n = size();
  indices.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) indices[static_cast<std::size_t>(i)] = i;
  for (int i = n - 1; i > 0; --i) {
    const auto j = static_cast<int>(rng.below(static_cast<std::uint64_t>(i) + 1));
    std::swap(indices[static_cast<std::size_t>(i)], indices[static_cast<std::size_t>(j)]);
  }
}

void RolloutBuffer::gather(const std::vector<int>& indices, int begin, int count,
                           Minibatch& out) const {
  const auto n = static_cast<std::size_t>(count);
  out.observations.resize(config_, count);
  out.actions.resize(n * static_cast<std::size_t>(heads_));
  out.old_log_probs.resize(n);
  out.old_values.resize(n);
  out.advantages.resize(n);
  out.returns.resize(n);
  const int points = config_.max_points;
  for (int k = 0; k < count; ++k) {
    const int i = indices[static_cast<std::size_t>(begin + k)];
    const auto si = static_cast<std::size_t>(i);
    const auto sk = static_cast<std::size_t>(k);
    out.observations.ego.col(k) = observations_.ego.col(i);
    out.observations.points.middleCols(static_cast<long>(k) * points, points) =
        observations_.points.middleCols(static_cast<long>(i) * points, points);
    out.observations.mask.col(k) = observations_.mask.col(i);
    std::copy_n(actions_.begin() + static_cast<long>(i) * heads_, heads_,
                out.actions.begin() + static_cast<long>(k) * heads_);
    out.old_log_probs[sk] = log_probs_[si];
    out.old_values[sk] = values_[si];
    out.advantages[sk] = advantages_[si];
    out.returns[sk] = returns_[si];
  }
}

}  // namespace parkbench::rl
