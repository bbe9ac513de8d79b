// Masked multi-head cross-attention: gradient checks (parameters, query, keys), exact zeros for
// padded points, and the no-valid-point case.
#include <catch2/catch.hpp>
#include <cmath>

#include "gradcheck.hpp"
#include "parkbench/rl/cross_attention.hpp"

using namespace parkbench;
using namespace parkbench::rl;
using parkbench::test::flat;
using parkbench::test::grad_check;
using parkbench::test::random_matrix;

namespace {
constexpr std::uint64_t kAttentionSeed = 777;
constexpr int kEmbed = 4, kHeads = 2, kPoints = 5, kBatch = 3;

struct Fixture {
  Rng rng{kAttentionSeed};
  Parameters<double> params;
  CrossAttention<double> attention{params, kEmbed, kHeads, "attn"};
  Eigen::MatrixXd query = random_matrix(rng, kEmbed, kBatch);
  Eigen::MatrixXd keys = random_matrix(rng, kEmbed, kPoints* kBatch);
  Eigen::MatrixXd mask = Eigen::MatrixXd::Ones(kPoints, kBatch);
  Eigen::MatrixXd r = random_matrix(rng, kEmbed, kBatch);  // loss = sum(r .* out)
  CrossAttentionCache<double> cache;
  CrossAttentionScratch<double> scratch;
  Mat<double> out, dquery, dkeys;

  Fixture() {
    attention.init(params, rng, 1.0);
    params.values() += random_matrix(rng, params.size(), 1, 0.1);  // non-zero biases
    mask(1, 0) = 0;  // sample 0: points 1 and 3 padded
    mask(3, 0) = 0;
    mask.col(1).setZero();  // sample 1: no valid point at all
    mask(4, 2) = 0;         // sample 2: last point padded
  }
  double loss() {
    attention.forward(params, query, keys, mask, cache, out);
    return (r.array() * out.array()).sum();
  }
  void backward() {
    loss();
    params.zero_grad();
    attention.backward(params, query, keys, cache, r, scratch, dquery, dkeys);
  }
};
}  // namespace

TEST_CASE("cross-attention weights are a softmax over valid points only", "[nn][attention]") {
  Fixture f;
  f.loss();
  REQUIRE(f.cache.weights.rows() == kPoints);
  REQUIRE(f.cache.weights.cols() == kBatch * kHeads);
  for (int b = 0; b < kBatch; ++b)
    for (int h = 0; h < kHeads; ++h) {
      const auto w = f.cache.weights.col(b * kHeads + h);
      for (int n = 0; n < kPoints; ++n)
        if (f.mask(n, b) == 0.0) CHECK(w(n) == 0.0);
      CHECK(w.sum() == Approx(b == 1 ? 0.0 : 1.0).margin(1e-12));
    }
  // Against a direct evaluation of head 0 of sample 2.
  const int d = kEmbed / kHeads;
  const auto wq = f.attention.query().weight(f.params);
  const auto wk = f.attention.key().weight(f.params);
  const Eigen::VectorXd q = wq * f.query.col(2) + f.attention.query().bias(f.params).col(0);
  Eigen::VectorXd s(kPoints - 1);
  for (int n = 0; n < kPoints - 1; ++n) {
    const Eigen::VectorXd k =
        wk * f.keys.col(2 * kPoints + n) + f.attention.key().bias(f.params).col(0);
    s(n) = q.head(d).dot(k.head(d)) / std::sqrt(double(d));
  }
  const Eigen::VectorXd expected = s.array().exp() / s.array().exp().sum();
  CHECK((f.cache.weights.col(2 * kHeads).head(kPoints - 1) - expected).norm() < 1e-12);
}

TEST_CASE("cross-attention with no valid point outputs the output bias", "[nn][attention]") {
  Fixture f;
  f.loss();
  CHECK(f.cache.context.col(1).isZero(0.0));
  CHECK((f.out.col(1) - f.attention.output().bias(f.params).col(0)).isZero(0.0));
  f.backward();
  // The query of that sample gets no gradient, and nothing is NaN.
  CHECK(f.dquery.col(1).isZero(0.0));
  CHECK(f.params.gradients().allFinite());
  CHECK(f.dkeys.middleCols(kPoints, kPoints).isZero(0.0));
}

TEST_CASE("padded points get exactly zero gradient and do not change the output",
          "[nn][attention]") {
  Fixture f;
  f.backward();
  for (int b = 0; b < kBatch; ++b)
    for (int n = 0; n < kPoints; ++n)
      if (f.mask(n, b) == 0.0) CHECK(f.dkeys.col(b * kPoints + n).isZero(0.0));
  const Mat<double> before = f.out;
  f.keys.col(1) *= 100.0;  // a padded point of sample 0
  f.keys.col(2 * kPoints + 4).setConstant(-50.0);
  f.loss();
  CHECK(f.out == before);
}

TEST_CASE("cross-attention gradients match finite differences", "[nn][attention][gradcheck]") {
  INFO("seed " << kAttentionSeed);
  Fixture f;
  f.backward();
  const Eigen::VectorXd dparams = f.params.gradients();
  const Eigen::MatrixXd dquery = f.dquery, dkeys = f.dkeys;
  auto loss = [&] { return f.loss(); };
  auto wrt_params = grad_check(f.params.values(), dparams, loss);
  INFO(wrt_params.describe("params"));
  CHECK(wrt_params.max_error <= 1.0);
  auto wrt_query = grad_check(
      flat(f.query), Eigen::Map<const Eigen::VectorXd>(dquery.data(), dquery.size()), loss);
  INFO(wrt_query.describe("query"));
  CHECK(wrt_query.max_error <= 1.0);
  auto wrt_keys =
      grad_check(flat(f.keys), Eigen::Map<const Eigen::VectorXd>(dkeys.data(), dkeys.size()), loss);
  INFO(wrt_keys.describe("keys"));
  CHECK(wrt_keys.max_error <= 1.0);
}

TEST_CASE("cross-attention in float agrees with double", "[nn][attention]") {
  Fixture f;
  f.loss();
  Parameters<float> params;
  CrossAttention<float> attention(params, kEmbed, kHeads, "attn");
  params.values() = f.params.values().cast<float>();
  CrossAttentionCache<float> cache;
  Mat<float> out;
  attention.forward(params, f.query.cast<float>(), f.keys.cast<float>(), f.mask.cast<float>(),
                    cache, out);
  CHECK((out.cast<double>() - f.out).cwiseAbs().maxCoeff() < 1e-5);
}
