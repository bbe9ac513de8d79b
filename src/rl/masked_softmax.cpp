#include "parkbench/rl/masked_softmax.hpp"

#include <cmath>
#include <limits>

namespace parkbench::rl {

template <class S>
int masked_softmax(const S* scores, const S* mask, int n, S* weights) {
  S max_score = -std::numeric_limits<S>::infinity();
  int valid = 0;
  for (int i = 0; i < n; ++i) {
    if (mask[i] > S(0.5)) {
      ++valid;
      if (scores[i] > max_score) max_score = scores[i];
    }
  }
  if (valid == 0) {
    for (int i = 0; i < n; ++i) weights[i] = S(0);
    return 0;
  }
  S sum = 0;
  for (int i = 0; i < n; ++i) {
    weights[i] = mask[i] > S(0.5) ? std::exp(scores[i] - max_score) : S(0);
    sum += weights[i];
  }
  const S inv = S(1) / sum;  // sum >= 1: the max term is exp(0)
  for (int i = 0; i < n; ++i) weights[i] *= inv;
  return valid;
}

template <class S>
void masked_softmax_backward(const S* weights, const S* dweights, int n, S* dscores) {
  S dot = 0;
  for (int i = 0; i < n; ++i) dot += weights[i] * dweights[i];
  for (int i = 0; i < n; ++i) dscores[i] = weights[i] * (dweights[i] - dot);
}

template int masked_softmax<float>(const float*, const float*, int, float*);
template int masked_softmax<double>(const double*, const double*, int, double*);
template void masked_softmax_backward<float>(const float*, const float*, int, float*);
template void masked_softmax_backward<double>(const double*, const double*, int, double*);

}  // namespace parkbench::rl
