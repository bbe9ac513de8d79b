#pragma once
// Running mean and variance of a vector quantity, merged batch by batch with Chan et al.'s
// parallel algorithm exactly as Stable-Baselines3's RunningMeanStd (common/running_mean_std.py):
// it starts at mean 0, variance 1 and a pseudo-count of 1e-4, and each update() folds in one
// batch's population mean and variance. VecNormalize-style observation and reward
// normalisation (classic/classic_trainer.hpp) is built on it.
#include <cstdint>
#include <vector>

namespace parkbench::rl {

class RunningMeanStd {
public:
  //! `dim` components; `epsilon` is the initial pseudo-count (SB3: 1e-4).
  explicit RunningMeanStd(int dim = 1, double epsilon = 1e-4);

  int dim() const { return static_cast<int>(mean_.size()); }
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& var() const { return var_; }
  double count() const { return count_; }

  //! Folds in `rows` samples, `samples` holding rows * dim values row-major.
  void update(const double* samples, int rows);
  //! (x - mean) / sqrt(var + epsilon), clipped to [-clip, clip] (SB3 VecNormalize.normalize_obs
  //! with its epsilon 1e-8 and clip_obs 10 as defaults); `in` and `out` hold dim values.
  void normalize(const float* in, float* out, double clip = 10.0, double epsilon = 1e-8) const;

private:
  std::vector<double> mean_, var_;
  double count_;
  std::vector<double> batch_mean_, batch_var_;  // scratch
};

}  // namespace parkbench::rl
