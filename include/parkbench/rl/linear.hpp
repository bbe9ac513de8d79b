#pragma once
// Fully connected layer y = W x + b on a batch (features x batch), with hand-written backward.
// The float instance runs on rl/dense_kernels.hpp (a sample's result does not depend on the
// batch it is in); the double one (gradient checks) on Eigen's products.
#include <string>

#include "parkbench/core/rng.hpp"
#include "parkbench/rl/parameters.hpp"

namespace parkbench::rl {

template <class S>
class Linear {
public:
  Linear() = default;
  //! Registers "<name>.weight" (out x in) and "<name>.bias" (out) in `params`.
  Linear(Parameters<S>& params, int in, int out, const std::string& name);

  int in() const { return in_; }
  int out() const { return out_; }
  int weight_offset() const { return weight_offset_; }
  int bias_offset() const { return bias_offset_; }
  Eigen::Map<const Mat<S>> weight(const Parameters<S>& p) const {
    return p.value(weight_offset_, out_, in_);
  }
  Eigen::Map<const Mat<S>> bias(const Parameters<S>& p) const {
    return p.value(bias_offset_, out_, 1);
  }

  //! Orthogonal weights scaled by `gain` (torch.nn.init.orthogonal_, as SB3 does), zero bias.
  void init_orthogonal(Parameters<S>& params, Rng& rng, double gain) const;

  //! y = W x + b; y is resized (allocates only when the shape grows or changes).
  void forward(const Parameters<S>& params, const Eigen::Ref<const Mat<S>>& x, Mat<S>& y) const;
  //! y = relu(W x + b) if `relu` (fused: one pass over y), else W x + b.
  void forward(const Parameters<S>& params, const Eigen::Ref<const Mat<S>>& x, Mat<S>& y,
               bool relu) const;
  //! The same into caller storage: x is in x n with column stride ldx, y is out x n (dense),
  //! neither resized (the single-observation path works on pre-sized buffers).
  void forward_into(const Parameters<S>& params, const S* x, int ldx, int n, S* y, bool relu) const;
  //! Accumulates dW += dy x^T and db += sum_cols dy into params' gradients; if `dx` is not null,
  //! writes dx = W^T dy (resized).
  void backward(Parameters<S>& params, const Eigen::Ref<const Mat<S>>& x,
                const Eigen::Ref<const Mat<S>>& dy, Mat<S>* dx) const;

private:
  int in_{0};
  int out_{0};
  int weight_offset_{0};
  int bias_offset_{0};
};

//! Fills `m` (rows x cols) with an orthogonal matrix times `gain`: a QR of a standard normal
//! matrix with the signs of R's diagonal folded in (torch.nn.init.orthogonal_).
template <class S>
void orthogonal_init(Eigen::Ref<Mat<S>> m, Rng& rng, double gain);

extern template class Linear<float>;
extern template class Linear<double>;

}  // namespace parkbench::rl
