#pragma once
// The PPO update (Schulman et al. 2017) as Stable-Baselines3's PPO.train(): n_epochs passes over
// the rollout in shuffled minibatches; per minibatch: advantage normalisation, the clipped
// surrogate + value + entropy loss (ppo_loss.hpp), back-propagation, global-norm clipping and an
// Adam step. Collecting the rollout is the Trainer's job (trainer.hpp).
//
// Each minibatch is split into kPpoShards fixed shards (a number independent of the thread
// count); each shard runs forward/backward on its own replica of the network, in parallel on a
// ThreadPool, and the shard gradients are summed in shard order. So an update gives bit-identical
// parameters for any num_threads. With a Communicator of N ranks (set_communicator), every rank
// holds the whole rollout, rank r runs only its block of shards, and the ranks exchange the shard
// outputs and gradients (allgather, rank order = shard order); every rank then sums the shard
// gradients in shard order and takes the same Adam step: the same bits as one process.
#include <memory>
#include <vector>

#include "parkbench/core/rng.hpp"
#include "parkbench/env/environment.hpp"
#include "parkbench/env/thread_pool.hpp"
#include "parkbench/mpi/communicator.hpp"
#include "parkbench/mpi/work_share.hpp"
#include "parkbench/rl/adam.hpp"
#include "parkbench/rl/demonstration.hpp"
#include "parkbench/rl/policy_network.hpp"
#include "parkbench/rl/ppo_config.hpp"
#include "parkbench/rl/rollout_buffer.hpp"

namespace parkbench::rl {

//! Means over one update, named as SB3 logs them ("train/...").
struct UpdateStats {
  double policy_loss{0.0};         //!< mean over all minibatches
  double value_loss{0.0};          //!< mean over all minibatches
  double entropy_loss{0.0};        //!< mean over all minibatches (-entropy)
  double loss{0.0};                //!< total loss of the last minibatch (as SB3)
  double approx_kl{0.0};           //!< mean over the last epoch's minibatches (as SB3)
  double clip_fraction{0.0};       //!< mean over all minibatches
  double explained_variance{0.0};  //!< 1 - Var(R - V) / Var(R) over the rollout
  double grad_norm{0.0};           //!< mean pre-clipping gradient norm
  int epochs{0};                   //!< epochs run (fewer if target_kl stopped early)
  int minibatches{0};              //!< optimiser steps taken
  bool early_stopped{false};       //!< target_kl triggered
  double bc_loss{0.0};             //!< mean demonstration cross-entropy (bc_coef > 0)
  double learning_rate{0.0};       //!< Adam step size of this update (after its schedule)
  double clip_range{0.0};          //!< surrogate clip epsilon of this update (after its schedule)
  double shard_s{0.0};             //!< wall time of this rank's shard forwards/backwards [s]
  double exchange_s{0.0};          //!< wall time of the ranks' shard exchanges (0: 1 rank) [s]
};

//! Sampling from the MultiDiscrete policy: one categorical per head, inverse CDF on rng.uniform()
//! (deterministic for a given Rng state). Writes the actions and returns sum_k log p_k(a_k).
float sample_actions(const float* logits, int heads, int choices, Rng& rng, int* actions);
//! Greedy actions (arg-max per head; lowest index on ties). Returns the log-prob.
float greedy_actions(const float* logits, int heads, int choices, int* actions);
//! Under `env`'s action masks (env/action_mask.hpp), head by head through
//! env.choose_masked_action: head k is sampled from its masked categorical with `uniforms[k]` (one
//! per head, drawn by the caller, so that the draws do not depend on the masks) in the state heads
//! 0..k-1 reach. `masks` gets heads * choices bytes; a head without an allowed choice gets 0 and
//! adds nothing. Returns the log-prob under the masked distribution.
float sample_masked_actions(const Environment& env, const float* logits, const double* uniforms,
                            int* actions, std::uint8_t* masks);
//! The same with the allowed arg-max per head (lowest index on ties).
float greedy_masked_actions(const Environment& env, const float* logits, int* actions,
                            std::uint8_t* masks);

//! Shards per minibatch (fixed, so that results do not depend on the thread count).
constexpr int kPpoShards = 4;

class Ppo {
public:
  //! Validates `config`; the optimiser is sized for `network` (which must outlive this).
  //! `num_threads` (>= 1, caller included) run the minibatch shards; it does not change results.
  Ppo(PolicyNetwork& network, const PpoConfig& config, int num_threads = 1);
  ~Ppo();
  Ppo(const Ppo&) = delete;
  Ppo& operator=(const Ppo&) = delete;

  const PpoConfig& config() const { return config_; }
  PolicyNetwork& network() { return network_; }
  Adam& optimizer() { return adam_; }
  const Adam& optimizer() const { return adam_; }

  //! One PPO update from a full buffer whose advantages are computed. Minibatch order comes from
  //! `rng`. `progress_remaining` (SB3's: 1 - env steps done / budget, clamped to [0, 1]) drives
  //! the learning-rate and clip-range schedules; constant schedules ignore it. Allocates only on
  //! the first call (scratch grows once).
  UpdateStats update(const RolloutBuffer& buffer, Rng& rng, double progress_remaining = 1.0);
  //! Demonstration samples for the bc_coef term (not owned; must outlive this; nullptr = none).
  //! Throws parkbench::Error if their action heads do not match the network.
  void set_demonstrations(const DemoSamples* demos);
  //! Splits the shards over the ranks of `comm` (not owned; must outlive this; nullptr or one
  //! rank: all shards here). Every rank must call update() with the same buffer and Rng state.
  void set_communicator(const mpi::Communicator* comm);

private:
  //! Per-shard state: a replica of the network (own gradients and backward scratch) and its
  //! slice of the minibatch.
  struct Shard {
    std::unique_ptr<PolicyNetwork> network;
    Minibatch minibatch;
    ForwardCache cache;
    NetworkOutput output;
    Mat<float> dlogits;
    Vec<float> dvalues;
    int begin{0}, count{0};  //!< columns of the minibatch
  };
  void run_shards(int phase);
  //! Ranks > 1: every shard's logits and values (phase 0) or gradients (phase 1) from the rank
  //! that ran it, into the shards of this rank that did not.
  void exchange_shards(int phase);
  double add_bc_gradient(Rng& rng);

  PolicyNetwork& network_;
  PpoConfig config_;
  Adam adam_;
  // Scratch reused across updates.
  std::vector<int> indices_;
  Minibatch minibatch_;
  std::vector<float> advantages_;
  NetworkOutput output_;
  Mat<float> dlogits_;
  const DemoSamples* demos_{nullptr};
  ObservationBatch bc_batch_;
  ForwardCache bc_cache_;
  NetworkOutput bc_output_;
  Mat<float> bc_dlogits_;
  Vec<float> bc_dvalues_;
  std::vector<int> bc_actions_;
  std::vector<std::uint8_t> bc_masks_;
  std::vector<float> bc_returns_;
  Vec<float> dvalues_;
  std::vector<Shard> shards_;
  std::unique_ptr<ThreadPool> pool_;
  const std::vector<int>* shard_indices_{nullptr};
  const RolloutBuffer* shard_buffer_{nullptr};
  int shard_offset_{0};
  const mpi::Communicator* comm_{nullptr};
  mpi::Block my_shards_{0, kPpoShards};
  std::vector<float> send_, received_;
  double exchange_s_{0.0}, shard_s_{0.0};
};

}  // namespace parkbench::rl
