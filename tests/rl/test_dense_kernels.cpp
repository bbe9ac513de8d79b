// rl/dense_kernels.hpp against brute-force double sums, for both instruction sets (where the CPU
// has AVX2 + FMA), on sizes that leave partial register tiles; plus the properties the network
// relies on: a column's result does not depend on the batch around it, and exact zero terms do
// not change a sum.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/rl/dense_kernels.hpp"

using namespace parkbench;
namespace kernels = parkbench::rl::kernels;

namespace {
constexpr std::uint64_t kSeed = 913;

std::vector<float> random_values(Rng& rng, std::size_t n) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.uniform(-1, 1));
  return v;
}

//! Runs `body` once per instruction set this CPU supports, restoring the active one after.
template <class Body>
void for_each_isa(Body body) {
  const kernels::Isa before = kernels::active_isa();
  for (const kernels::Isa isa : {kernels::Isa::Generic, kernels::Isa::Avx2Fma}) {
    if (!kernels::supported(isa)) continue;
    kernels::set_isa(isa);
    INFO("kernels " << kernels::to_string(isa));
    body();
  }
  kernels::set_isa(before);
}

const int kShapes[][3] = {{32, 32, 9}, {5, 3, 7}, {17, 2, 4}, {33, 13, 1}, {64, 64, 6}, {1, 64, 5}};
}  // namespace

TEST_CASE("affine matches a double-precision sum, with and without bias and ReLU", "[kernels]") {
  INFO("seed " << kSeed);
  Rng rng(kSeed);
  for (const auto& shape : kShapes) {
    const int out = shape[0], in = shape[1], n = shape[2], ldx = in + 3;
    INFO("out " << out << " in " << in << " n " << n);
    const auto w = random_values(rng, static_cast<std::size_t>(out * in));
    const auto b = random_values(rng, static_cast<std::size_t>(out));
    const auto x = random_values(rng, static_cast<std::size_t>(ldx * n));
    for (const bool bias : {false, true})
      for (const bool relu : {false, true})
        for_each_isa([&] {
          std::vector<float> y(static_cast<std::size_t>(out * n), 99.0f);
          kernels::affine(w.data(), bias ? b.data() : nullptr, out, in, x.data(), ldx, n, y.data(),
                          relu);
          for (int j = 0; j < n; ++j)
            for (int i = 0; i < out; ++i) {
              double ref = bias ? b[static_cast<std::size_t>(i)] : 0.0;
              for (int k = 0; k < in; ++k)
                ref += static_cast<double>(w[static_cast<std::size_t>(i + k * out)]) *
                       x[static_cast<std::size_t>(k + j * ldx)];
              if (relu) ref = std::max(ref, 0.0);
              CHECK(y[static_cast<std::size_t>(i + j * out)] ==
                    Approx(ref).margin(1e-5 * (in + 1)));
            }
        });
  }
}

TEST_CASE("accumulate_outer, row sums and the transposed product match double sums", "[kernels]") {
  INFO("seed " << kSeed);
  Rng rng(kSeed + 1);
  for (const auto& shape : kShapes) {
    const int out = shape[0], in = shape[1], n = shape[2];
    INFO("out " << out << " in " << in << " n " << n);
    const auto dy = random_values(rng, static_cast<std::size_t>(out * n));
    const auto x = random_values(rng, static_cast<std::size_t>(in * n));
    const auto w = random_values(rng, static_cast<std::size_t>(out * in));
    const auto dw0 = random_values(rng, static_cast<std::size_t>(out * in));
    for_each_isa([&] {
      std::vector<float> dw = dw0, db(static_cast<std::size_t>(out), 0.5f),
                         dx(static_cast<std::size_t>(in * n));
      kernels::accumulate_outer(dy.data(), out, out, x.data(), in, in, n, dw.data());
      kernels::accumulate_row_sums(dy.data(), out, out, n, db.data());
      kernels::transposed_product(w.data(), out, in, dy.data(), out, n, dx.data());
      for (int i = 0; i < out; ++i) {
        double row_sum = 0.5;
        for (int j = 0; j < n; ++j) row_sum += dy[static_cast<std::size_t>(i + j * out)];
        CHECK(db[static_cast<std::size_t>(i)] == Approx(row_sum).margin(1e-5 * n));
        for (int k = 0; k < in; ++k) {
          double ref = dw0[static_cast<std::size_t>(i + k * out)];
          for (int j = 0; j < n; ++j)
            ref += static_cast<double>(dy[static_cast<std::size_t>(i + j * out)]) *
                   x[static_cast<std::size_t>(k + j * in)];
          CHECK(dw[static_cast<std::size_t>(i + k * out)] == Approx(ref).margin(1e-5 * (n + 1)));
        }
      }
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < in; ++k) {
          double ref = 0.0;
          for (int i = 0; i < out; ++i)
            ref += static_cast<double>(w[static_cast<std::size_t>(i + k * out)]) *
                   dy[static_cast<std::size_t>(i + j * out)];
          CHECK(dx[static_cast<std::size_t>(k + j * in)] == Approx(ref).margin(1e-5 * out));
        }
    });
  }
}

TEST_CASE("a column's result is the same bits in any batch, and zero terms change nothing",
          "[kernels]") {
  INFO("seed " << kSeed);
  Rng rng(kSeed + 2);
  const int out = 32, in = 32, n = 11;
  const auto w = random_values(rng, static_cast<std::size_t>(out * in));
  const auto b = random_values(rng, static_cast<std::size_t>(out));
  const auto x = random_values(rng, static_cast<std::size_t>(in * n));
  for_each_isa([&] {
    std::vector<float> batch(static_cast<std::size_t>(out * n)),
        single(static_cast<std::size_t>(out));
    kernels::affine(w.data(), b.data(), out, in, x.data(), in, n, batch.data(), false);
    for (int j = 0; j < n; ++j) {
      kernels::affine(w.data(), b.data(), out, in, x.data() + j * in, in, 1, single.data(), false);
      for (int i = 0; i < out; ++i)
        REQUIRE(single[static_cast<std::size_t>(i)] ==
                batch[static_cast<std::size_t>(i + j * out)]);
    }
    // dW over n columns equals dW over the same columns with zero-gradient columns between them
    // (the padded points the network leaves out).
    const auto dy = random_values(rng, static_cast<std::size_t>(out * n));
    std::vector<float> padded_dy, padded_x;
    for (int j = 0; j < n; ++j) {
      padded_dy.insert(padded_dy.end(), dy.begin() + j * out, dy.begin() + (j + 1) * out);
      padded_x.insert(padded_x.end(), x.begin() + j * in, x.begin() + (j + 1) * in);
      padded_dy.insert(padded_dy.end(), static_cast<std::size_t>(out), 0.0f);
      padded_x.insert(padded_x.end(), static_cast<std::size_t>(in), 0.25f);
    }
    std::vector<float> dw(static_cast<std::size_t>(out * in), 0.0f), dw_padded = dw;
    kernels::accumulate_outer(dy.data(), out, out, x.data(), in, in, n, dw.data());
    kernels::accumulate_outer(padded_dy.data(), out, out, padded_x.data(), in, in, 2 * n,
                              dw_padded.data());
    CHECK(dw == dw_padded);
  });
}

TEST_CASE("the instruction sets are named and checked", "[kernels]") {
  CHECK(std::string(kernels::to_string(kernels::Isa::Generic)) == "generic");
  CHECK(std::string(kernels::to_string(kernels::Isa::Avx2Fma)) == "avx2_fma");
  CHECK(kernels::supported(kernels::Isa::Generic));
  if (!kernels::supported(kernels::Isa::Avx2Fma))
    CHECK_THROWS_AS(kernels::set_isa(kernels::Isa::Avx2Fma), Error);
  else
    CHECK_NOTHROW(kernels::set_isa(kernels::active_isa()));
}

TEST_CASE("relu_backward and the row sums give the same bits in both sets", "[kernels]") {
  INFO("seed " << kSeed);
  Rng rng(kSeed + 3);
  const int out = 37, n = 13;  // partial vectors at both ends
  const auto y = random_values(rng, static_cast<std::size_t>(out * n));
  const auto g0 = random_values(rng, static_cast<std::size_t>(out * n));
  // Eigen's form, the reference: g *= (y > 0).cast<float>() (negative g times 0 gives -0).
  Eigen::ArrayXf expected = Eigen::Map<const Eigen::ArrayXf>(g0.data(), out * n);
  expected *= (Eigen::Map<const Eigen::ArrayXf>(y.data(), out * n) > 0.0f).cast<float>();
  std::vector<std::vector<float>> sums;
  for_each_isa([&] {
    std::vector<float> g = g0;
    kernels::relu_backward(y.data(), g.data(), out * n);
    for (int i = 0; i < out * n; ++i) {
      REQUIRE(std::signbit(g[static_cast<std::size_t>(i)]) == std::signbit(expected(i)));
      REQUIRE(g[static_cast<std::size_t>(i)] == expected(i));
    }
    std::vector<float> db(static_cast<std::size_t>(out), 0.25f);
    kernels::accumulate_row_sums(g0.data(), out, out, n, db.data());
    sums.push_back(db);
  });
  for (const auto& s : sums) CHECK(s == sums.front());
}
