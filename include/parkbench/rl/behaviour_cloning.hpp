#pragma once
// Behaviour cloning: supervised pre-training of the actor on demonstrations (cross-entropy on
// every action head) and of the critic on their returns (squared error), before PPO fine-tunes
// the network. Not in the paper: it is how we give PPO a policy that already parks
// (docs/training.md, "Demonstrations").
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "parkbench/rl/demonstration.hpp"
#include "parkbench/rl/masked_categorical.hpp"
#include "parkbench/rl/policy_network.hpp"

namespace parkbench::rl {

struct BehaviourCloningConfig {
  int epochs{40};              //!< passes over the samples
  int batch_size{256};         //!< samples per Adam step
  double learning_rate{1e-3};  //!< Adam step size
  double value_coef{0.5};      //!< weight of the value loss
  double max_grad_norm{1.0};   //!< global-norm clipping
  std::uint64_t seed{0};       //!< minibatch shuffling
  void validate() const;       //!< throws parkbench::Error naming the field
};

//! Loss terms of one minibatch.
struct BcLossTerms {
  double action_loss{0.0};     //!< mean over samples of -sum_heads log pi(a_head)
  double value_loss{0.0};      //!< mean (V - R)^2
  double loss{0.0};            //!< action_loss + value_coef * value_loss
  double head_accuracy{0.0};   //!< share of heads whose arg-max is the demonstrated action
  double chunk_accuracy{0.0};  //!< share of samples with every head right
};

//! The behaviour-cloning loss of `size` samples (logits head-major, `heads * choices` per
//! sample) and its gradients d loss / d logits and d loss / d values (either may be null).
//! With `masks` (heads * choices per sample, 1 = allowed; null: none) each head's cross-entropy
//! is under the categorical over its allowed choices (masked_categorical.hpp); a head that does
//! not count (no allowed choice, or the demonstrated one masked) adds nothing and is not right.
//! Header-only and templated so that the tests check it by finite differences in double.
template <class T>
BcLossTerms bc_loss(int size, int heads, int choices, const T* logits, const T* values,
                    const int* actions, const T* returns, double value_coef,
                    T* grad_logits = nullptr, T* grad_values = nullptr,
                    const std::uint8_t* masks = nullptr) {
  BcLossTerms terms;
  if (size <= 0) return terms;
  const double inv_n = 1.0 / size;
  int right_heads = 0, right_chunks = 0;
  for (int b = 0; b < size; ++b) {
    bool all_right = true;
    for (int k = 0; k < heads; ++k) {
      const T* z = logits + (b * heads + k) * choices;
      const int a = actions[b * heads + k];
      if (masks) {
        const std::uint8_t* mask = masks + (b * heads + k) * choices;
        T log_prob, entropy;
        masked_head_log_prob_entropy(z, mask, choices, a, log_prob, entropy);
        terms.action_loss -= static_cast<double>(log_prob) * inv_n;
        if (head_counts(mask, choices, a) && greedy_masked_head(z, mask, choices) == a)
          ++right_heads;
        else
          all_right = false;
        if (grad_logits)  // d(-log p_a)/dz: -1 times d log p_a / dz
          masked_head_gradient(z, mask, choices, a, -inv_n, 0.0,
                               grad_logits + (b * heads + k) * choices);
        continue;
      }
      T m = z[0];
      int best = 0;
      for (int j = 1; j < choices; ++j)
        if (z[j] > m) m = z[j], best = j;
      double sum = 0.0;
      for (int j = 0; j < choices; ++j) sum += std::exp(static_cast<double>(z[j] - m));
      const double lse = static_cast<double>(m) + std::log(sum);
      terms.action_loss -= (static_cast<double>(z[a]) - lse) * inv_n;
      if (best == a)
        ++right_heads;
      else
        all_right = false;
      if (grad_logits) {
        T* g = grad_logits + (b * heads + k) * choices;
        for (int j = 0; j < choices; ++j)
          g[j] = static_cast<T>((std::exp(static_cast<double>(z[j]) - lse) - (j == a ? 1.0 : 0.0)) *
                                inv_n);
      }
    }
    if (all_right) ++right_chunks;
    const double err = static_cast<double>(values[b]) - static_cast<double>(returns[b]);
    terms.value_loss += err * err * inv_n;
    if (grad_values) grad_values[b] = static_cast<T>(value_coef * 2.0 * err * inv_n);
  }
  terms.loss = terms.action_loss + value_coef * terms.value_loss;
  terms.head_accuracy = static_cast<double>(right_heads) / (size * heads);
  terms.chunk_accuracy = static_cast<double>(right_chunks) / size;
  return terms;
}

//! One epoch's means over its minibatches.
struct BcEpochStats {
  int epoch{0};  //!< 1-based
  BcLossTerms terms{};
  double elapsed_s{0.0};
};

//! Trains `network` on `samples` (actions must have network.config().action_heads per sample and
//! indices below action_choices; throws parkbench::Error otherwise, or on no samples). Calls
//! `on_epoch` after each epoch. Deterministic for a given seed.
std::vector<BcEpochStats> behaviour_clone(
    PolicyNetwork& network, const DemoSamples& samples, const BehaviourCloningConfig& config,
    const std::function<void(const BcEpochStats&)>& on_epoch = {});

}  // namespace parkbench::rl
