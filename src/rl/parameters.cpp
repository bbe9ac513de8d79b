#include "parkbench/rl/parameters.hpp"

#include "parkbench/rl/activation.hpp"

namespace parkbench::rl {

template <class S>
int Parameters<S>::add(const std::string& name, int rows, int cols) {
  const int offset = size();
  blocks_.push_back({name, offset, rows, cols});
  const int total = offset + rows * cols;
  values_.conservativeResize(total);
  gradients_.conservativeResize(total);
  values_.tail(rows * cols).setZero();
  gradients_.tail(rows * cols).setZero();
  return offset;
}

template class Parameters<float>;
template class Parameters<double>;

const char* to_string(Activation activation) {
  return config::name_of(activation, kActivationNames);
}

}  // namespace parkbench::rl
