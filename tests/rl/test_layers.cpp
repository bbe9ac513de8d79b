// Linear, activations, layer norm and masked softmax: forward values and finite-difference
// gradient checks in double precision.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "gradcheck.hpp"
#include "parkbench/rl/activation.hpp"
#include "parkbench/rl/layer_norm.hpp"
#include "parkbench/rl/linear.hpp"
#include "parkbench/rl/masked_softmax.hpp"

using namespace parkbench;
using namespace parkbench::rl;
using parkbench::test::flat;
using parkbench::test::grad_check;
using parkbench::test::random_matrix;

namespace {
constexpr std::uint64_t kLayersSeed = 20240611;
}

TEST_CASE("Linear forward is W x + b per column", "[nn]") {
  Parameters<float> params;
  Linear<float> layer(params, 3, 2, "fc");
  REQUIRE(params.size() == 3 * 2 + 2);
  REQUIRE(params.blocks().size() == 2);
  CHECK(params.blocks()[0].name == "fc.weight");
  params.values() << 1, 2, 3, 4, 5, 6, 0.5f, -1;  // column-major W = [1 3 5; 2 4 6]
  Mat<float> x(3, 2), y;
  x << 1, 0, 0, 1, 1, 2;
  layer.forward(params, x, y);
  REQUIRE(y.rows() == 2);
  REQUIRE(y.cols() == 2);
  CHECK(y(0, 0) == Approx(1 + 5 + 0.5));
  CHECK(y(1, 0) == Approx(2 + 6 - 1));
  CHECK(y(0, 1) == Approx(3 + 10 + 0.5));
  CHECK(y(1, 1) == Approx(4 + 12 - 1));
}

TEST_CASE("Linear gradients match finite differences", "[nn][gradcheck]") {
  INFO("seed " << kLayersSeed);
  Rng rng(kLayersSeed);
  Parameters<double> params;
  Linear<double> layer(params, 4, 3, "fc");
  layer.init_orthogonal(params, rng, 1.0);
  params.values().tail(3) = random_matrix(rng, 3, 1);  // non-zero bias
  Eigen::MatrixXd x = random_matrix(rng, 4, 5);
  const Eigen::MatrixXd r = random_matrix(rng, 3, 5);  // loss = sum(r .* y)
  Mat<double> y, dx;
  auto loss = [&] {
    layer.forward(params, x, y);
    return (r.array() * y.array()).sum();
  };
  params.zero_grad();
  layer.backward(params, x, r, &dx);
  const Eigen::VectorXd dparams = params.gradients();
  auto wrt_params = grad_check(params.values(), dparams, loss);
  INFO(wrt_params.describe("params"));
  CHECK(wrt_params.max_error <= 1.0);
  const Eigen::MatrixXd dx_copy = dx;
  auto wrt_x =
      grad_check(flat(x), Eigen::Map<const Eigen::VectorXd>(dx_copy.data(), dx_copy.size()), loss);
  INFO(wrt_x.describe("input"));
  CHECK(wrt_x.max_error <= 1.0);

  // Gradients accumulate (PPO sums minibatch terms before a step).
  layer.backward(params, x, r, nullptr);
  CHECK((params.gradients() - 2.0 * dparams).norm() < 1e-12);
}

TEST_CASE("orthogonal init is orthogonal, scaled and seed-deterministic", "[nn]") {
  for (const auto& shape : std::vector<std::pair<int, int>>{{3, 7}, {7, 3}, {5, 5}}) {
    Rng rng(kLayersSeed);
    Mat<double> m(shape.first, shape.second);
    orthogonal_init<double>(m, rng, 2.0);
    const Mat<double> gram = shape.first <= shape.second ? Mat<double>(m * m.transpose())
                                                         : Mat<double>(m.transpose() * m);
    const auto k = std::min(shape.first, shape.second);
    CHECK((gram - 4.0 * Mat<double>::Identity(k, k)).norm() < 1e-10);
    Rng again(kLayersSeed), other(kLayersSeed + 1);
    Mat<double> m2(shape.first, shape.second), m3(shape.first, shape.second);
    orthogonal_init<double>(m2, again, 2.0);
    orthogonal_init<double>(m3, other, 2.0);
    CHECK(m == m2);
    CHECK(m != m3);
  }
}

TEST_CASE("activation gradients match finite differences", "[nn][gradcheck]") {
  INFO("seed " << kLayersSeed);
  for (const Activation kind : {Activation::Tanh, Activation::ReLU}) {
    INFO(to_string(kind));
    Rng rng(kLayersSeed);
    Eigen::MatrixXd x = random_matrix(rng, 4, 3);
    // Keep inputs away from ReLU's kink so the finite difference is meaningful.
    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (std::abs(x.data()[i]) < 0.1) x.data()[i] = 0.3;
    const Eigen::MatrixXd r = random_matrix(rng, 4, 3);
    Eigen::MatrixXd y;
    auto loss = [&] {
      y = x;
      activate(kind, y);
      return (r.array() * y.array()).sum();
    };
    loss();
    Eigen::MatrixXd grad = r;
    activation_backward(kind, y, grad);
    auto check =
        grad_check(flat(x), Eigen::Map<const Eigen::VectorXd>(grad.data(), grad.size()), loss);
    INFO(check.describe("input"));
    CHECK(check.max_error <= 1.0);
  }
  Eigen::MatrixXd z(1, 3);
  z << -1.0, 0.0, 2.0;
  activate(Activation::ReLU, z);
  CHECK(z(0, 0) == 0.0);
  CHECK(z(0, 2) == 2.0);
}

TEST_CASE("LayerNorm normalises each column and its gradients match", "[nn][gradcheck]") {
  INFO("seed " << kLayersSeed);
  Rng rng(kLayersSeed);
  Parameters<double> params;
  LayerNorm<double> norm(params, 5, "ln");
  norm.init(params);
  Eigen::MatrixXd x = random_matrix(rng, 5, 4, 2.0);
  LayerNormCache<double> cache;
  Mat<double> y, dx;
  norm.forward(params, x, cache, y);
  for (Eigen::Index b = 0; b < y.cols(); ++b) {
    CHECK(std::abs(y.col(b).mean()) < 1e-12);
    CHECK(y.col(b).squaredNorm() / 5.0 == Approx(1.0).epsilon(1e-4));
  }
  params.values() = random_matrix(rng, params.size(), 1);  // non-trivial gain and bias
  const Eigen::MatrixXd r = random_matrix(rng, 5, 4);
  auto loss = [&] {
    norm.forward(params, x, cache, y);
    return (r.array() * y.array()).sum();
  };
  loss();
  params.zero_grad();
  norm.backward(params, cache, r, dx);
  const Eigen::VectorXd dparams = params.gradients();
  const Eigen::MatrixXd dx_copy = dx;
  auto wrt_params = grad_check(params.values(), dparams, loss);
  INFO(wrt_params.describe("params"));
  CHECK(wrt_params.max_error <= 1.0);
  auto wrt_x =
      grad_check(flat(x), Eigen::Map<const Eigen::VectorXd>(dx_copy.data(), dx_copy.size()), loss);
  INFO(wrt_x.describe("input"));
  CHECK(wrt_x.max_error <= 1.0);
}

TEST_CASE("masked softmax ignores padding and its gradient matches", "[nn][gradcheck]") {
  INFO("seed " << kLayersSeed);
  Rng rng(kLayersSeed);
  const int n = 6;
  Eigen::VectorXd scores = random_matrix(rng, n, 1, 2.0);
  const Eigen::VectorXd mask = (Eigen::VectorXd(n) << 1, 0, 1, 1, 0, 1).finished();
  const Eigen::VectorXd r = random_matrix(rng, n, 1);
  Eigen::VectorXd w(n), ds(n);
  REQUIRE(masked_softmax(scores.data(), mask.data(), n, w.data()) == 4);
  CHECK(w.sum() == Approx(1.0));
  CHECK(w(1) == 0.0);
  CHECK(w(4) == 0.0);
  // Against the plain softmax of the valid entries.
  const double z =
      std::exp(scores(0)) + std::exp(scores(2)) + std::exp(scores(3)) + std::exp(scores(5));
  CHECK(w(3) == Approx(std::exp(scores(3)) / z));

  masked_softmax_backward(w.data(), r.data(), n, ds.data());
  CHECK(ds(1) == 0.0);
  CHECK(ds(4) == 0.0);
  auto loss = [&] {
    Eigen::VectorXd tmp(n);
    masked_softmax(scores.data(), mask.data(), n, tmp.data());
    return r.dot(tmp);
  };
  auto check = grad_check(scores, ds, loss);
  INFO(check.describe("scores"));
  CHECK(check.max_error <= 1.0);

  // Large scores must not overflow (the max is subtracted first).
  Eigen::VectorXd big = Eigen::VectorXd::Constant(n, 1000.0);
  masked_softmax(big.data(), mask.data(), n, w.data());
  CHECK(w.sum() == Approx(1.0));
}

TEST_CASE("masked softmax with no valid entry gives zero weights and zero gradient", "[nn]") {
  const double scores[3] = {1.0, -2.0, 3.0}, mask[3] = {0, 0, 0}, dw[3] = {1.0, 2.0, 3.0};
  double w[3] = {7, 7, 7}, ds[3] = {7, 7, 7};
  CHECK(masked_softmax(scores, mask, 3, w) == 0);
  masked_softmax_backward(w, dw, 3, ds);
  for (int i = 0; i < 3; ++i) {
    CHECK(w[i] == 0.0);
    CHECK(ds[i] == 0.0);
  }
}
