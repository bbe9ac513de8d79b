#include "parkbench/rl/running_mean_std.hpp"

#include <algorithm>
#include <cmath>

namespace parkbench::rl {

RunningMeanStd::RunningMeanStd(int dim, double epsilon)
    : mean_(static_cast<std::size_t>(dim), 0.0),
      var_(static_cast<std::size_t>(dim), 1.0),
      count_(epsilon),
      batch_mean_(mean_.size()),
      batch_var_(mean_.size()) {}

void RunningMeanStd::update(const double* samples, int rows) {
  if (rows <= 0) return;
  const std::size_t d = mean_.size();
  std::fill(batch_mean_.begin(), batch_mean_.end(), 0.0);
  std::fill(batch_var_.begin(), batch_var_.end(), 0.0);
  for (int r = 0; r < rows; ++r)
    for (std::size_t k = 0; k < d; ++k)
      batch_mean_[k] += samples[static_cast<std::size_t>(r) * d + k];
  for (std::size_t k = 0; k < d; ++k) batch_mean_[k] /= rows;
  for (int r = 0; r < rows; ++r)
    for (std::size_t k = 0; k < d; ++k) {
      const double e = samples[static_cast<std::size_t>(r) * d + k] - batch_mean_[k];
      batch_var_[k] += e * e;
    }
  // update_from_moments: the population variance of the batch, merged with the running moments.
  const double batch_count = rows;
  const double total = count_ + batch_count;
  for (std::size_t k = 0; k < d; ++k) {
    const double batch_var = batch_var_[k] / batch_count;
    const double delta = batch_mean_[k] - mean_[k];
    const double m_a = var_[k] * count_;
    const double m_b = batch_var * batch_count;
    const double m2 = m_a + m_b + delta * delta * count_ * batch_count / total;
    mean_[k] = mean_[k] + delta * batch_count / total;
    var_[k] = m2 / total;
  }
  count_ = total;
}

void RunningMeanStd::normalize(const float* in, float* out, double clip, double epsilon) const {
  for (std::size_t k = 0; k < mean_.size(); ++k) {
    const double z = (static_cast<double>(in[k]) - mean_[k]) / std::sqrt(var_[k] + epsilon);
    out[k] = static_cast<float>(std::clamp(z, -clip, clip));
  }
}

}  // namespace parkbench::rl
