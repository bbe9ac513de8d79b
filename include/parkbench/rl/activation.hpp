#pragma once
// Element-wise activations with backward passes written in terms of the forward OUTPUT, so that
// the cache holds one matrix per layer.
#include <cstdint>
#include <type_traits>

#include "parkbench/core/field_table.hpp"
#include "parkbench/rl/dense_kernels.hpp"
#include "parkbench/rl/parameters.hpp"

namespace parkbench::rl {

enum class Activation : std::int32_t { Tanh = 0, ReLU = 1 };
inline constexpr config::Choice<Activation> kActivationNames[] = {{"relu", Activation::ReLU},
                                                                  {"tanh", Activation::Tanh}};
const char* to_string(Activation activation);

//! In place: x <- f(x).
template <class Derived>
void activate(Activation kind, Eigen::MatrixBase<Derived>& x) {
  if (kind == Activation::Tanh)
    x.derived() = x.array().tanh().matrix();
  else
    x.derived() = x.array().max(typename Derived::Scalar(0)).matrix();
}

//! In place: grad <- grad * f'(.), where `output` = f(input) from the forward pass.
//! tanh' = 1 - y^2; relu' = [y > 0] (the sub-gradient 0 at the kink, as torch).
template <class DerivedY, class DerivedG>
void activation_backward(Activation kind, const Eigen::MatrixBase<DerivedY>& output,
                         Eigen::MatrixBase<DerivedG>& grad) {
  using S = typename DerivedG::Scalar;
  if constexpr (std::is_same_v<DerivedY, Mat<float>> && std::is_same_v<DerivedG, Mat<float>>) {
    if (kind == Activation::ReLU) {  // the network's own matrices: the kernels' vector path
      kernels::relu_backward(output.derived().data(), grad.derived().data(), grad.size());
      return;
    }
  }
  if (kind == Activation::Tanh)
    grad.derived().array() *= S(1) - output.array().square();
  else
    grad.derived().array() *= (output.array() > S(0)).template cast<S>();
}

}  // namespace parkbench::rl
