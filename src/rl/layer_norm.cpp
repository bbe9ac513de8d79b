#include "parkbench/rl/layer_norm.hpp"

#include <cmath>

namespace parkbench::rl {

template <class S>
LayerNorm<S>::LayerNorm(Parameters<S>& params, int features, const std::string& name, double eps)
    : features_(features), eps_(eps) {
  gain_offset_ = params.add(name + ".gain", features, 1);
  bias_offset_ = params.add(name + ".bias", features, 1);
}

template <class S>
void LayerNorm<S>::init(Parameters<S>& params) const {
  params.value(gain_offset_, features_, 1).setOnes();
  params.value(bias_offset_, features_, 1).setZero();
}

template <class S>
void LayerNorm<S>::forward(const Parameters<S>& params, const Eigen::Ref<const Mat<S>>& x,
                           LayerNormCache<S>& cache, Mat<S>& y) const {
  const Eigen::Index batch = x.cols();
  cache.normalized.resize(features_, batch);
  cache.inv_std.resize(batch);
  y.resize(features_, batch);
  const auto gain = params.value(gain_offset_, features_, 1).col(0).array();
  const auto bias = params.value(bias_offset_, features_, 1).col(0).array();
  const S n = static_cast<S>(features_);
  for (Eigen::Index b = 0; b < batch; ++b) {
    const S mean = x.col(b).sum() / n;
    cache.normalized.col(b) = x.col(b).array() - mean;
    const S var = cache.normalized.col(b).squaredNorm() / n;  // biased, as torch
    const S inv = S(1) / std::sqrt(var + static_cast<S>(eps_));
    cache.inv_std(b) = inv;
    cache.normalized.col(b) *= inv;
    y.col(b) = cache.normalized.col(b).array() * gain + bias;
  }
}

template <class S>
void LayerNorm<S>::backward(Parameters<S>& params, const LayerNormCache<S>& cache,
                            const Eigen::Ref<const Mat<S>>& dy, Mat<S>& dx) const {
  const Eigen::Index batch = dy.cols();
  auto dgain = params.gradient(gain_offset_, features_, 1).col(0);
  auto dbias = params.gradient(bias_offset_, features_, 1).col(0);
  const auto gain = params.value(gain_offset_, features_, 1).col(0).array();
  dx.resize(features_, batch);
  const S n = static_cast<S>(features_);
  for (Eigen::Index b = 0; b < batch; ++b) {
    const auto xhat = cache.normalized.col(b).array();
    dgain.array() += dy.col(b).array() * xhat;
    dbias += dy.col(b);
    // dx = inv/n * (n g - sum g - xhat * sum(g xhat)), g = dy * gain.
    dx.col(b) = dy.col(b).array() * gain;
    const S sum_g = dx.col(b).sum();
    const S sum_gx = (dx.col(b).array() * xhat).sum();
    dx.col(b) = (cache.inv_std(b) / n) * (n * dx.col(b).array() - sum_g - xhat * sum_gx);
  }
}

template class LayerNorm<float>;
template class LayerNorm<double>;

}  // namespace parkbench::rl
