#pragma once
// Flat parameter and gradient storage shared by all layers of a network, so that the optimiser,
// gradient clipping and (de)serialisation see one contiguous vector (as torch's
// parameters_to_vector would give).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace parkbench::rl {

//! Column-major dynamic matrix / vector of scalar S. Throughout rl/, a batch is stored with one
//! sample per COLUMN (features x batch), so that a layer is y = W x + b on whole blocks.
template <class S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;

//! One named tensor inside the flat vector (a rows x cols column-major matrix, or a vector with
//! cols = 1).
struct ParameterBlock {
  std::string name;  //!< e.g. "point_encoder.0.weight"
  int offset{0};     //!< first index in the flat vector
  int rows{0};
  int cols{0};
  int size() const { return rows * cols; }
};

//! Owns the flat values and gradients. Layers register blocks at construction and keep only
//! offsets, so the vectors may grow while a network is being built.
template <class S>
class Parameters {
public:
  //! Appends a zero-initialised rows x cols block and returns its offset. Set-up only.
  int add(const std::string& name, int rows, int cols);

  int size() const { return static_cast<int>(values_.size()); }
  const std::vector<ParameterBlock>& blocks() const { return blocks_; }

  Vec<S>& values() { return values_; }
  const Vec<S>& values() const { return values_; }
  Vec<S>& gradients() { return gradients_; }
  const Vec<S>& gradients() const { return gradients_; }
  void zero_grad() { gradients_.setZero(); }

  //! Views of a block as a matrix (no copy).
  Eigen::Map<Mat<S>> value(int offset, int rows, int cols) {
    return {values_.data() + offset, rows, cols};
  }
  Eigen::Map<const Mat<S>> value(int offset, int rows, int cols) const {
    return {values_.data() + offset, rows, cols};
  }
  Eigen::Map<Mat<S>> gradient(int offset, int rows, int cols) {
    return {gradients_.data() + offset, rows, cols};
  }

private:
  Vec<S> values_;
  Vec<S> gradients_;
  std::vector<ParameterBlock> blocks_;
};

extern template class Parameters<float>;
extern template class Parameters<double>;

}  // namespace parkbench::rl
