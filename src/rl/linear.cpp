#include "parkbench/rl/linear.hpp"

#include <Eigen/QR>
#include <type_traits>

#include "parkbench/rl/dense_kernels.hpp"

namespace parkbench::rl {

namespace {
constexpr int kNarrowInput = 4;  //!< inputs up to this width skip Eigen's GEMM in forward
}  // namespace

template <class S>
void orthogonal_init(Eigen::Ref<Mat<S>> m, Rng& rng, double gain) {
  const Eigen::Index rows = m.rows(), cols = m.cols();
  if (rows == 0 || cols == 0) return;
  // torch: QR of the taller orientation, so Q has orthonormal columns; transposed back after.
  const bool transpose = rows < cols;
  const Eigen::Index r = transpose ? cols : rows, c = transpose ? rows : cols;
  Eigen::MatrixXd a(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) a(i, j) = rng.normal();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(r, c);
  const Eigen::MatrixXd rr = qr.matrixQR();
  for (Eigen::Index j = 0; j < c; ++j)
    if (rr(j, j) < 0.0) q.col(j) = -q.col(j);  // sign(diag R) makes the result uniform
  q *= gain;
  if (transpose)
    m = q.transpose().cast<S>();
  else
    m = q.cast<S>();
}

template <class S>
Linear<S>::Linear(Parameters<S>& params, int in, int out, const std::string& name)
    : in_(in), out_(out) {
  weight_offset_ = params.add(name + ".weight", out, in);
  bias_offset_ = params.add(name + ".bias", out, 1);
}

template <class S>
void Linear<S>::init_orthogonal(Parameters<S>& params, Rng& rng, double gain) const {
  orthogonal_init<S>(params.value(weight_offset_, out_, in_), rng, gain);
  params.value(bias_offset_, out_, 1).setZero();
}

template <class S>
void Linear<S>::forward(const Parameters<S>& params, const Eigen::Ref<const Mat<S>>& x,
                        Mat<S>& y) const {
  forward(params, x, y, false);
}

template <class S>
void Linear<S>::forward(const Parameters<S>& params, const Eigen::Ref<const Mat<S>>& x, Mat<S>& y,
                        bool relu) const {
  y.resize(out_, x.cols());
  forward_into(params, x.data(), static_cast<int>(x.outerStride()), static_cast<int>(x.cols()),
               y.data(), relu);
}

template <class S>
void Linear<S>::forward_into(const Parameters<S>& params, const S* x, int ldx, int n, S* y,
                             bool relu) const {
  const S* w = params.values().data() + weight_offset_;
  const S* b = params.values().data() + bias_offset_;
  if constexpr (std::is_same_v<S, float>) {
    kernels::affine(w, b, out_, in_, x, ldx, n, y, relu);
  } else {
    // The double instance (gradient checks) keeps Eigen's products. Bias first, then
    // accumulate: Eigen's "y = W x" zero-fills y before its GEMM.
    const Eigen::Map<const Mat<S>, 0, Eigen::OuterStride<>> xs(x, in_, n,
                                                               Eigen::OuterStride<>(ldx));
    Eigen::Map<Mat<S>> ys(y, out_, n);
    for (int j = 0; j < n; ++j) {
      S* yj = y + static_cast<Eigen::Index>(j) * out_;
      for (int i = 0; i < out_; ++i) yj[i] = b[i];
      if (in_ <= kNarrowInput) {
        // A GEMM of depth 2 (the point encoder's first layer) spends its time packing.
        for (int k = 0; k < in_; ++k) {
          const S xk = xs(k, j);
          const S* wk = w + static_cast<Eigen::Index>(k) * out_;
          for (int i = 0; i < out_; ++i) yj[i] += wk[i] * xk;
        }
      }
    }
    if (in_ > kNarrowInput) ys.noalias() += weight(params) * xs;
    if (relu) ys = ys.array().max(S(0)).matrix();
  }
}

template <class S>
void Linear<S>::backward(Parameters<S>& params, const Eigen::Ref<const Mat<S>>& x,
                         const Eigen::Ref<const Mat<S>>& dy, Mat<S>* dx) const {
  if constexpr (std::is_same_v<S, float>) {
    const int n = static_cast<int>(dy.cols());
    const auto lddy = static_cast<int>(dy.outerStride());
    S* grads = params.gradients().data();
    kernels::accumulate_outer(dy.data(), lddy, out_, x.data(), static_cast<int>(x.outerStride()),
                              in_, n, grads + weight_offset_);
    kernels::accumulate_row_sums(dy.data(), lddy, out_, n, grads + bias_offset_);
    if (dx) {
      dx->resize(in_, n);
      kernels::transposed_product(params.values().data() + weight_offset_, out_, in_, dy.data(),
                                  lddy, n, dx->data());
    }
  } else {
    params.gradient(weight_offset_, out_, in_).noalias() += dy * x.transpose();
    params.gradient(bias_offset_, out_, 1).col(0) += dy.rowwise().sum();
    if (dx) {
      dx->resize(in_, dy.cols());
      dx->noalias() = weight(params).transpose() * dy;
    }
  }
}

template void orthogonal_init<float>(Eigen::Ref<Mat<float>>, Rng&, double);
template void orthogonal_init<double>(Eigen::Ref<Mat<double>>, Rng&, double);
template class Linear<float>;
template class Linear<double>;

}  // namespace parkbench::rl
