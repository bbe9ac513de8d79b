#pragma once
// Layer normalisation over the features of each sample (column), with learnable gain and bias.
#include <string>

#include "parkbench/rl/parameters.hpp"

namespace parkbench::rl {

template <class S>
struct LayerNormCache {
  Mat<S> normalized;  //!< (x - mean) / sqrt(var + eps), features x batch
  Vec<S> inv_std;     //!< one per column
};

template <class S>
class LayerNorm {
public:
  LayerNorm() = default;
  //! Registers "<name>.gain" (init 1) and "<name>.bias" (init 0).
  LayerNorm(Parameters<S>& params, int features, const std::string& name, double eps = 1e-5);

  int features() const { return features_; }
  //! Sets gain to 1 and bias to 0.
  void init(Parameters<S>& params) const;
  void forward(const Parameters<S>& params, const Eigen::Ref<const Mat<S>>& x,
               LayerNormCache<S>& cache, Mat<S>& y) const;
  //! Accumulates gain/bias gradients; writes dx (resized).
  void backward(Parameters<S>& params, const LayerNormCache<S>& cache,
                const Eigen::Ref<const Mat<S>>& dy, Mat<S>& dx) const;

private:
  int features_{0};
  int gain_offset_{0};
  int bias_offset_{0};
  double eps_{1e-5};
};

extern template class LayerNorm<float>;
extern template class LayerNorm<double>;

}  // namespace parkbench::rl
