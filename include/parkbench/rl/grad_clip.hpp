#pragma once
// Global-norm gradient clipping, as torch.nn.utils.clip_grad_norm_ (used by SB3 PPO with
// max_grad_norm = 0.5).
#include <Eigen/Core>

namespace parkbench::rl {

//! Scales `grads` by max_norm / (norm + 1e-6) when that factor is < 1. Returns the L2 norm
//! BEFORE clipping (accumulated in double). max_norm <= 0 or non-finite norm: no scaling.
float clip_grad_norm(Eigen::Ref<Eigen::VectorXf> grads, float max_norm);

}  // namespace parkbench::rl
