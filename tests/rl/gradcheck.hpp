#pragma once
// Finite-difference gradient checking for the rl tests: central differences in double
// precision, compared with a relative-plus-absolute tolerance.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <sstream>
#include <string>

#include "parkbench/core/rng.hpp"

namespace parkbench::test {

struct GradCheckResult {
  double max_error{0.0};  //!< max |analytic - numeric| / (abs_tol + rel_tol * max(|a|, |n|))
  int worst_index{-1};
  double analytic{0.0}, numeric{0.0};
  std::string describe(const std::string& what) const {
    std::ostringstream out;
    out << what << ": worst index " << worst_index << " analytic " << analytic << " numeric "
        << numeric << " (normalised error " << max_error << ")";
    return out.str();
  }
};

//! Perturbs each entry of `x` by +-eps, evaluates `loss`, and compares the central difference
//! with `analytic` (same size as x). `x` is restored afterwards. A result with max_error <= 1
//! passes.
inline GradCheckResult grad_check(Eigen::Ref<Eigen::VectorXd> x, const Eigen::VectorXd& analytic,
                                  const std::function<double()>& loss, double eps = 1e-6,
                                  double rel_tol = 1e-5, double abs_tol = 1e-7) {
  GradCheckResult result;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double saved = x(i);
    x(i) = saved + eps;
    const double plus = loss();
    x(i) = saved - eps;
    const double minus = loss();
    x(i) = saved;
    const double numeric = (plus - minus) / (2.0 * eps);
    const double scale = abs_tol + rel_tol * std::max(std::abs(analytic(i)), std::abs(numeric));
    const double error = std::abs(analytic(i) - numeric) / scale;
    if (error > result.max_error || result.worst_index < 0) {
      result.max_error = error;
      result.worst_index = static_cast<int>(i);
      result.analytic = analytic(i);
      result.numeric = numeric;
    }
  }
  return result;
}

//! Matrix of standard normals from `rng` (deterministic).
inline Eigen::MatrixXd random_matrix(Rng& rng, Eigen::Index rows, Eigen::Index cols,
                                     double scale = 1.0) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = scale * rng.normal();
  return m;
}

//! View of a matrix as a flat vector (for grad_check on inputs).
inline Eigen::Map<Eigen::VectorXd> flat(Eigen::MatrixXd& m) { return {m.data(), m.size()}; }

}  // namespace parkbench::test
