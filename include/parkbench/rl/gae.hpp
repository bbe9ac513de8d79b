#pragma once
// Generalised advantage estimation (Schulman et al. 2016), as Stable-Baselines3 computes it in
// RolloutBuffer.compute_returns_and_advantage (paper section 3.5: "SB3 ... PPO").
#include <cstdint>

namespace parkbench::rl {

//! Layout of every array below: `n_steps * n_envs` entries, index `t * n_envs + e` (time-major,
//! the order a vector env fills them).
struct GaeInput {
  int n_steps{0};
  int n_envs{0};
  const float* rewards{nullptr};       //!< r_t (truncation bootstrap already folded in)
  const float* values{nullptr};        //!< V(s_t) from the rollout
  const std::uint8_t* dones{nullptr};  //!< 1 if the episode ended after step t (either reason)
  const float* last_values{nullptr};   //!< n_envs entries: V(s_T) of the observation after the
                                       //!< rollout, bootstrapped unless that step ended an episode
};

//! delta_t = r_t + gamma * (1 - done_t) * V(s_{t+1}) - V(s_t)
//! A_t     = delta_t + gamma * lambda * (1 - done_t) * A_{t+1}
//! R_t     = A_t + V(s_t)            (the value target, "returns" in SB3)
//! Writes `advantages` and `returns` (n_steps * n_envs each). Accumulates in double.
void compute_gae(const GaeInput& in, double gamma, double gae_lambda, float* advantages,
                 float* returns);

}  // namespace parkbench::rl
