#pragma once
// The PPO objective of Schulman et al. (2017) exactly as Stable-Baselines3's PPO.train() forms it
// (paper section 3.5 trains with SB3's PPO), for a MultiDiscrete policy: every action head is an
// independent categorical, so log-prob and entropy are sums over heads (sequence chunking,
// section 3.6). With action masks (env/action_mask.hpp) every head is the categorical over its
// allowed choices (masked_categorical.hpp), as sb3-contrib's MaskablePPO. Returns the loss terms,
// the diagnostics and the analytic gradients with respect to the logits and values, which the
// network back-propagates. Header-only and templated on the scalar so that the tests can check the
// gradients by finite differences in double.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "parkbench/rl/masked_categorical.hpp"

namespace parkbench::rl {

//! The coefficients the loss needs (a view of PpoConfig).
struct PpoLossParams {
  double clip_range{0.2};                 //!< epsilon of the clipped surrogate
  std::optional<double> clip_range_vf{};  //!< value clipping around the old value; none = off
  double ent_coef{0.001};                 //!< entropy bonus weight
  double vf_coef{0.5};                    //!< value loss weight
};

//! One minibatch, all arrays contiguous. Row b of `logits` holds heads * choices values
//! (head-major); row b of `actions` holds `heads` indices.
template <class T>
struct PpoBatch {
  using Scalar = T;
  int size{0};
  int heads{1};
  int choices{8};
  const T* logits{nullptr};         //!< size * heads * choices, current policy
  const T* values{nullptr};         //!< size, current value head
  const int* actions{nullptr};      //!< size * heads, the actions taken in the rollout
  const T* old_log_probs{nullptr};  //!< size, log pi_old(a|s) from the rollout
  const T* old_values{nullptr};     //!< size, V_old(s) from the rollout (value clipping only)
  const T* advantages{nullptr};     //!< size, already normalised if normalisation is on
  const T* returns{nullptr};        //!< size, value targets
  //! size * heads * choices, 1 = allowed (the rollout's masks); null: no masking.
  const std::uint8_t* masks{nullptr};
};

//! SB3's logged quantities for one minibatch ("train/..." keys).
struct PpoLossTerms {
  double policy_loss{0.0};    //!< -mean(min(r A, clip(r) A))
  double value_loss{0.0};     //!< mean((R - V_pred)^2)
  double entropy_loss{0.0};   //!< -mean(H), H summed over heads
  double loss{0.0};           //!< policy_loss + ent_coef * entropy_loss + vf_coef * value_loss
  double approx_kl{0.0};      //!< mean((r - 1) - log r), Schulman's low-variance estimator
  double clip_fraction{0.0};  //!< share of samples with |r - 1| > clip_range
};

namespace detail {
//! log-sum-exp of one head's logits (max-shifted so that it never overflows).
template <class T>
T log_sum_exp(const T* z, int n) {
  T m = z[0];
  for (int j = 1; j < n; ++j) m = std::max(m, z[j]);
  T sum = 0;
  for (int j = 0; j < n; ++j) sum += std::exp(z[j] - m);
  return m + std::log(sum);
}
}  // namespace detail

//! log pi(a|s) and entropy of one sample: sums over the heads' categoricals; with `masks`
//! (heads * choices, null: none) each head's is restricted to its allowed choices.
template <class T>
void multi_categorical_log_prob_entropy(const T* logits, const int* actions, int heads, int choices,
                                        T& log_prob, T& entropy,
                                        const std::uint8_t* masks = nullptr) {
  log_prob = 0;
  entropy = 0;
  for (int k = 0; k < heads; ++k) {
    if (masks) {
      T head_log_prob, head_entropy;
      masked_head_log_prob_entropy(logits + k * choices, masks + k * choices, choices, actions[k],
                                   head_log_prob, head_entropy);
      log_prob += head_log_prob;
      entropy += head_entropy;
      continue;
    }
    const T* z = logits + k * choices;
    const T lse = detail::log_sum_exp(z, choices);
    log_prob += z[actions[k]] - lse;
    // H = -sum p log p = lse - sum p z
    T expected_z = 0;
    for (int j = 0; j < choices; ++j) expected_z += std::exp(z[j] - lse) * z[j];
    entropy += lse - expected_z;
  }
}

//! (A - mean) / (std + 1e-8) with the unbiased std, as SB3 does per minibatch (when size > 1).
template <class T>
void normalize_advantages(const T* in, int n, T* out) {
  if (n <= 1) {
    std::copy(in, in + n, out);
    return;
  }
  double mean = 0.0;
  for (int i = 0; i < n; ++i) mean += in[i];
  mean /= n;
  double var = 0.0;
  for (int i = 0; i < n; ++i) var += (in[i] - mean) * (in[i] - mean);
  const double std_dev = std::sqrt(var / (n - 1));
  for (int i = 0; i < n; ++i) out[i] = static_cast<T>((in[i] - mean) / (std_dev + 1e-8));
}

//! Evaluates the PPO loss of one minibatch and writes dloss/dlogits (size * heads * choices)
//! and dloss/dvalues (size). Never allocates; either gradient pointer may be null.
template <class T>
PpoLossTerms ppo_loss(const PpoBatch<T>& batch, const PpoLossParams& params,
                      typename PpoBatch<T>::Scalar* grad_logits = nullptr,
                      typename PpoBatch<T>::Scalar* grad_values = nullptr) {
  PpoLossTerms terms;
  if (batch.size <= 0) return terms;
  const int row = batch.heads * batch.choices;
  const double inv_n = 1.0 / batch.size;
  const double eps = params.clip_range;
  double pg_sum = 0.0, vl_sum = 0.0, ent_sum = 0.0, kl_sum = 0.0;
  int clipped = 0;
  for (int b = 0; b < batch.size; ++b) {
    const T* z = batch.logits + b * row;
    const int* a = batch.actions + b * batch.heads;
    const std::uint8_t* m =
        batch.masks ? batch.masks + static_cast<std::ptrdiff_t>(b) * row : nullptr;
    T log_prob, entropy;
    multi_categorical_log_prob_entropy(z, a, batch.heads, batch.choices, log_prob, entropy, m);
    const double adv = batch.advantages[b];
    const double log_ratio = static_cast<double>(log_prob) - batch.old_log_probs[b];
    const double ratio = std::exp(log_ratio);
    const double surr1 = ratio * adv;
    const double surr2 = std::clamp(ratio, 1.0 - eps, 1.0 + eps) * adv;
    pg_sum += std::min(surr1, surr2);
    kl_sum += (ratio - 1.0) - log_ratio;
    if (std::abs(ratio - 1.0) > eps) ++clipped;
    ent_sum += entropy;

    double value_pred = batch.values[b];
    double dvalue_pred_dvalue = 1.0;
    if (params.clip_range_vf) {
      const double c = *params.clip_range_vf;
      const double diff = value_pred - batch.old_values[b];
      value_pred = batch.old_values[b] + std::clamp(diff, -c, c);
      if (diff < -c || diff > c) dvalue_pred_dvalue = 0.0;
    }
    const double verr = value_pred - batch.returns[b];
    vl_sum += verr * verr;

    if (grad_values)
      grad_values[b] = static_cast<T>(params.vf_coef * 2.0 * verr * dvalue_pred_dvalue * inv_n);
    if (grad_logits) {
      // min() passes the gradient of the unclipped term only when it is the smaller one; the
      // clipped term is constant in the logits outside [1 - eps, 1 + eps].
      const double dloss_dlogp = surr1 <= surr2 ? -adv * ratio * inv_n : 0.0;
      const double dloss_dentropy = -params.ent_coef * inv_n;
      T* g = grad_logits + b * row;
      for (int k = 0; k < batch.heads; ++k) {
        const T* zk = z + k * batch.choices;
        if (m) {
          masked_head_gradient(zk, m + k * batch.choices, batch.choices, a[k], dloss_dlogp,
                               dloss_dentropy, g + k * batch.choices);
          continue;
        }
        const double lse = detail::log_sum_exp(zk, batch.choices);
        double head_entropy = 0.0;
        for (int j = 0; j < batch.choices; ++j) {
          const double lp = zk[j] - lse;
          head_entropy -= std::exp(lp) * lp;
        }
        for (int j = 0; j < batch.choices; ++j) {
          const double lp = zk[j] - lse;
          const double p = std::exp(lp);
          // d log p_a / dz_j = [j == a] - p_j;  dH / dz_j = -p_j (log p_j + H)
          const double dlogp = (j == a[k] ? 1.0 : 0.0) - p;
          const double dent = -p * (lp + head_entropy);
          g[k * batch.choices + j] = static_cast<T>(dloss_dlogp * dlogp + dloss_dentropy * dent);
        }
      }
    }
  }
  terms.policy_loss = -pg_sum * inv_n;
  terms.value_loss = vl_sum * inv_n;
  terms.entropy_loss = -ent_sum * inv_n;
  terms.loss =
      terms.policy_loss + params.ent_coef * terms.entropy_loss + params.vf_coef * terms.value_loss;
  terms.approx_kl = kl_sum * inv_n;
  terms.clip_fraction = clipped * inv_n;
  return terms;
}

}  // namespace parkbench::rl
