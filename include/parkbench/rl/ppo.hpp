#pragma once
// The PPO update (Schulman et al. 2017) as Stable-Baselines3's PPO.train(): n_epochs passes over
// the rollout in shuffled minibatches; per minibatch: advantage normalisation, the clipped
// surrogate + value + entropy loss (ppo_loss.hpp), back-propagation, global-norm clipping and an
// Adam step. Collecting the rollout is the Trainer's job (trainer.hpp).
#include <vector>

#include "parkbench/rl/adam.hpp"
#include "parkbench/rl/policy_network.hpp"
#include "parkbench/rl/ppo_config.hpp"
#include "parkbench/rl/rollout_buffer.hpp"
#include "parkbench/rng.hpp"

namespace parkbench::rl {

//! Means over one update, named as SB3 logs them ("train/...").
struct UpdateStats {
  double policy_loss {0.0};         //!< mean over all minibatches
  double value_loss {0.0};          //!< mean over all minibatches
  double entropy_loss {0.0};        //!< mean over all minibatches (-entropy)
  double loss {0.0};                //!< total loss of the last minibatch (as SB3)
  double approx_kl {0.0};           //!< mean over the last epoch's minibatches (as SB3)
  double clip_fraction {0.0};       //!< mean over all minibatches
  double explained_variance {0.0};  //!< 1 - Var(R - V) / Var(R) over the rollout
  double grad_norm {0.0};           //!< mean pre-clipping gradient norm
  int epochs {0};                   //!< epochs run (fewer if target_kl stopped early)
  int minibatches {0};              //!< optimiser steps taken
  bool early_stopped {false};       //!< target_kl triggered
};

//! Sampling from the MultiDiscrete policy: one categorical per head, inverse CDF on rng.uniform()
//! (deterministic for a given Rng state). Writes the actions and returns sum_k log p_k(a_k).
float sample_actions(const float* logits, int heads, int choices, Rng& rng, int* actions);
//! Greedy actions (arg-max per head; lowest index on ties). Returns the log-prob.
float greedy_actions(const float* logits, int heads, int choices, int* actions);

class Ppo {
public:
  //! Validates `config`; the optimiser is sized for `network` (which must outlive this).
  Ppo(PolicyNetwork& network, const PpoConfig& config);

  const PpoConfig& config() const { return config_; }
  PolicyNetwork& network() { return network_; }
  Adam& optimizer() { return adam_; }
  const Adam& optimizer() const { return adam_; }

  //! One PPO update from a full buffer whose advantages are computed. Minibatch order comes from
  //! `rng`. Allocates only on the first call (scratch grows once).
  UpdateStats update(const RolloutBuffer& buffer, Rng& rng);

private:
  PolicyNetwork& network_;
  PpoConfig config_;
  Adam adam_;
  // Scratch reused across updates.
  std::vector<int> indices_;
  Minibatch minibatch_;
  std::vector<float> advantages_;
  ForwardCache cache_;
  NetworkOutput output_;
  Mat<float> dlogits_;
  Vec<float> dvalues_;
};

}  // namespace parkbench::rl
