#pragma once
// One action head's categorical restricted to its allowed choices (env/action_mask.hpp), as
// sb3-contrib's MaskableCategorical: masked logits count as -inf, so a masked choice has
// probability 0, contributes 0 to the entropy and gets gradient 0. A head with no allowed choice
// (a dead end, or a chunk head after the episode ends) is not part of the action: it contributes
// 0 to log-probability and entropy. A null mask allows every choice and computes exactly what the
// unmasked categorical does, operation for operation. Header-only and templated so that the tests
// check the gradients by finite differences in double.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace parkbench::rl {

//! Whether choice j is allowed by `mask` (null: every choice).
inline bool allowed(const std::uint8_t* mask, int j) { return mask == nullptr || mask[j] != 0; }

//! log-sum-exp over the allowed entries (max-shifted so that it never overflows); -inf when none
//! is allowed.
template <class T>
T masked_log_sum_exp(const T* z, const std::uint8_t* mask, int n) {
  T m = -std::numeric_limits<T>::infinity();
  for (int j = 0; j < n; ++j)
    if (allowed(mask, j)) m = std::max(m, z[j]);
  if (m == -std::numeric_limits<T>::infinity()) return m;
  T sum = 0;
  for (int j = 0; j < n; ++j)
    if (allowed(mask, j)) sum += std::exp(z[j] - m);
  return m + std::log(sum);
}

//! Whether a head counts in the action: some choice is allowed and `action` is one of them.
inline bool head_counts(const std::uint8_t* mask, int n, int action) {
  if (mask == nullptr) return true;
  if (action < 0 || action >= n || mask[action] == 0) return false;
  return true;
}

//! log p(action) and the entropy of one head (0 and 0 when it does not count).
template <class T>
void masked_head_log_prob_entropy(const T* z, const std::uint8_t* mask, int n, int action,
                                  T& log_prob, T& entropy) {
  log_prob = 0;
  entropy = 0;
  if (!head_counts(mask, n, action)) return;
  const T lse = masked_log_sum_exp(z, mask, n);
  log_prob = z[action] - lse;
  // H = -sum p log p = lse - sum p z
  T expected_z = 0;
  for (int j = 0; j < n; ++j)
    if (allowed(mask, j)) expected_z += std::exp(z[j] - lse) * z[j];
  entropy = lse - expected_z;
}

//! g_j = dlogp_coef * d log p(action) / dz_j + dentropy_coef * dH / dz_j for one head's n logits;
//! zero for masked choices and for a head that does not count.
template <class T>
void masked_head_gradient(const T* z, const std::uint8_t* mask, int n, int action,
                          double dlogp_coef, double dentropy_coef, T* g) {
  std::fill(g, g + n, T(0));
  if (!head_counts(mask, n, action)) return;
  const double lse = masked_log_sum_exp(z, mask, n);
  double head_entropy = 0.0;
  for (int j = 0; j < n; ++j) {
    if (!allowed(mask, j)) continue;
    const double lp = z[j] - lse;
    head_entropy -= std::exp(lp) * lp;
  }
  for (int j = 0; j < n; ++j) {
    if (!allowed(mask, j)) continue;
    const double lp = z[j] - lse;
    const double p = std::exp(lp);
    // d log p_a / dz_j = [j == a] - p_j;  dH / dz_j = -p_j (log p_j + H)
    const double dlogp = (j == action ? 1.0 : 0.0) - p;
    const double dent = -p * (lp + head_entropy);
    g[j] = static_cast<T>(dlogp_coef * dlogp + dentropy_coef * dent);
  }
}

//! Inverse-CDF sample of one head from uniform `u` in [0, 1) over the allowed choices; `log_prob`
//! gets its log-probability. With no allowed choice: -1 and log_prob 0.
template <class T>
int sample_masked_head(const T* z, const std::uint8_t* mask, int n, double u, double& log_prob) {
  log_prob = 0.0;
  const double lse = masked_log_sum_exp(z, mask, n);
  if (lse == -std::numeric_limits<double>::infinity()) return -1;
  double cdf = 0.0;
  int chosen = -1;
  for (int j = 0; j < n; ++j) {
    if (!allowed(mask, j)) continue;
    chosen = j;  // rounding may leave the CDF a hair below 1: then the last allowed one
    cdf += std::exp(z[j] - lse);
    if (u < cdf) break;
  }
  log_prob = z[chosen] - lse;
  return chosen;
}

//! The allowed arg-max (lowest index on ties); -1 with no allowed choice.
template <class T>
int greedy_masked_head(const T* z, const std::uint8_t* mask, int n) {
  int best = -1;
  for (int j = 0; j < n; ++j)
    if (allowed(mask, j) && (best < 0 || z[j] > z[best])) best = j;
  return best;
}

}  // namespace parkbench::rl
