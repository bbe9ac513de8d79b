#pragma once
// Softmax over the valid entries of a score vector: padded entries (mask 0) get weight exactly 0,
// and with no valid entry all weights are 0 (instead of torch's NaN), so gradients stay finite.
#include "parkbench/rl/parameters.hpp"

namespace parkbench::rl {

//! weights_i = exp(s_i - max) / sum_valid exp(s_j - max) for mask_i > 0.5, else 0.
//! Returns the number of valid entries. Never allocates.
template <class S>
int masked_softmax(const S* scores, const S* mask, int n, S* weights);

//! d scores_i = w_i (dw_i - sum_j w_j dw_j); zero for masked entries (w_i = 0). Never allocates.
template <class S>
void masked_softmax_backward(const S* weights, const S* dweights, int n, S* dscores);

}  // namespace parkbench::rl
