#include "parkbench/rl/rollout_buffer.hpp"

#include <algorithm>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/rl/gae.hpp"

namespace parkbench::rl {

RolloutBuffer::RolloutBuffer(const NetworkConfig& config, int n_steps, int n_envs, bool masked)
    : config_(config),
      n_steps_(n_steps),
      n_envs_(n_envs),
      heads_(config.action_heads),
      row_(config.logits_size()),
      masked_(masked) {
  if (n_steps <= 0)
    throw Error(
        parkbench::detail::field_message("RolloutBuffer", "n_steps", n_steps, "must be > 0"));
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
  if (masked_) masks_.assign(total * static_cast<std::size_t>(row_), 1);
}

void RolloutBuffer::set_observation(int env, const Observation& observation) {
  observations_.set(pos_ * n_envs_ + env, observation);
}

void RolloutBuffer::set_transition(int env, const int* actions, float log_prob, float value,
                                   float reward, bool done, const std::uint8_t* masks) {
  const int i = pos_ * n_envs_ + env;
  if (masked_ && masks)
    std::copy(masks, masks + row_, masks_.begin() + static_cast<long>(i) * row_);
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
  out.masks.resize(masked_ ? n * static_cast<std::size_t>(row_) : 0);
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
    if (masked_)
      std::copy_n(masks_.begin() + static_cast<long>(i) * row_, row_,
                  out.masks.begin() + static_cast<long>(k) * row_);
  }
}

namespace {
template <class T>
std::size_t bytes_of(const std::vector<T>& v) {
  return v.size() * sizeof(T);
}
template <class M>
std::size_t bytes_of_matrix(const M& m) {
  return static_cast<std::size_t>(m.size()) * sizeof(float);
}
}  // namespace

template <class Self, class F>
void RolloutBuffer::for_each_array(Self& self, F&& f) {
  f(self.observations_.ego.data(), bytes_of_matrix(self.observations_.ego));
  f(self.observations_.points.data(), bytes_of_matrix(self.observations_.points));
  f(self.observations_.mask.data(), bytes_of_matrix(self.observations_.mask));
  f(self.actions_.data(), bytes_of(self.actions_));
  f(self.log_probs_.data(), bytes_of(self.log_probs_));
  f(self.values_.data(), bytes_of(self.values_));
  f(self.rewards_.data(), bytes_of(self.rewards_));
  f(self.advantages_.data(), bytes_of(self.advantages_));
  f(self.returns_.data(), bytes_of(self.returns_));
  f(self.dones_.data(), bytes_of(self.dones_));
  f(self.masks_.data(), bytes_of(self.masks_));
}

void RolloutBuffer::pack(std::vector<std::uint8_t>& bytes) const {
  bytes.clear();
  for_each_array(*this, [&bytes](const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + size);
  });
}

void RolloutBuffer::unpack(const std::uint8_t* bytes, std::size_t size) {
  std::size_t expected = 0;
  for_each_array(*this, [&expected](const void*, std::size_t n) { expected += n; });
  if (size != expected)
    throw Error("RolloutBuffer::unpack: " + std::to_string(size) + " bytes for a buffer of " +
                std::to_string(expected) + " (ranks with different configs?)");
  for_each_array(*this, [&bytes](void* data, std::size_t n) {
    std::copy_n(bytes, n, static_cast<std::uint8_t*>(data));
    bytes += n;
  });
  pos_ = n_steps_;
}

void RolloutBuffer::copy_envs_from(const RolloutBuffer& part, int first_env) {
  if (part.n_steps_ != n_steps_ || !part.full() || first_env < 0 ||
      first_env + part.n_envs_ > n_envs_ || part.heads_ != heads_ || part.masked_ != masked_)
    throw Error("RolloutBuffer::copy_envs_from: a part of " + std::to_string(part.n_envs_) +
                " envs x " + std::to_string(part.n_steps_) + " steps does not fit at env " +
                std::to_string(first_env) + " of " + std::to_string(n_envs_) + " x " +
                std::to_string(n_steps_));
  const int points = config_.max_points;
  const auto heads = static_cast<std::size_t>(heads_);
  for (int t = 0; t < n_steps_; ++t)
    for (int e = 0; e < part.n_envs_; ++e) {
      const int from = t * part.n_envs_ + e, to = t * n_envs_ + first_env + e;
      const auto sf = static_cast<std::size_t>(from), st = static_cast<std::size_t>(to);
      observations_.ego.col(to) = part.observations_.ego.col(from);
      observations_.points.middleCols(static_cast<long>(to) * points, points) =
          part.observations_.points.middleCols(static_cast<long>(from) * points, points);
      observations_.mask.col(to) = part.observations_.mask.col(from);
      std::copy_n(part.actions_.begin() + static_cast<long>(sf * heads), heads,
                  actions_.begin() + static_cast<long>(st * heads));
      log_probs_[st] = part.log_probs_[sf];
      values_[st] = part.values_[sf];
      rewards_[st] = part.rewards_[sf];
      advantages_[st] = part.advantages_[sf];
      returns_[st] = part.returns_[sf];
      dones_[st] = part.dones_[sf];
      if (masked_)
        std::copy_n(part.masks_.begin() + static_cast<long>(sf) * row_, row_,
                    masks_.begin() + static_cast<long>(st) * row_);
    }
  pos_ = n_steps_;
}

}  // namespace parkbench::rl
