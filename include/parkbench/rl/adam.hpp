#pragma once
// Adam (Kingma & Ba 2015) exactly as torch.optim.Adam without weight decay / amsgrad, with the
// eps = 1e-5 that SB3's ActorCriticPolicy passes for PPO.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>

#include "parkbench/rl/grad_clip.hpp"

namespace parkbench::rl {

struct AdamConfig {
  double learning_rate{3e-4};  //!< step size alpha (SB3 PPO default 3e-4)
  double beta1{0.9};           //!< first-moment decay
  double beta2{0.999};         //!< second-moment decay
  double eps{1e-5};            //!< denominator term (SB3 PPO: 1e-5; torch default 1e-8)
  //! Throws parkbench::Error naming the field and value.
  void validate() const;
};

class Adam {
public:
  //! Validates `config`; state sized for `num_parameters`.
  Adam(const AdamConfig& config, int num_parameters);

  const AdamConfig& config() const { return config_; }
  //! For learning-rate schedules (SB3 updates the lr before each epoch's steps).
  void set_learning_rate(double learning_rate) { config_.learning_rate = learning_rate; }
  std::int64_t steps() const { return step_; }
  const Eigen::VectorXf& first_moment() const { return m_; }
  const Eigen::VectorXf& second_moment() const { return v_; }
  int size() const { return static_cast<int>(m_.size()); }

  //! One update of `params` from `grads` (same size as the state; asserted). No allocation:
  //!   m = b1 m + (1-b1) g;  v = b2 v + (1-b2) g^2;  t += 1
  //!   p -= lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
  void step(Eigen::Ref<Eigen::VectorXf> params, const Eigen::Ref<const Eigen::VectorXf>& grads);
  //! Zeroes the moments and the step count.
  void reset();

  //! Binary blob: header (magic "PBADAM", version, size, step, config), m, v, FNV-1a checksum.
  std::string serialize() const;
  //! Restores state (and config) from serialize()'s output. Throws parkbench::Error naming
  //! `context` (e.g. a file name) on bad magic/version, truncation, checksum or size mismatch.
  void deserialize(std::string_view bytes, const std::string& context = "adam state");

private:
  AdamConfig config_;
  Eigen::VectorXf m_, v_;
  std::int64_t step_{0};
};

}  // namespace parkbench::rl
