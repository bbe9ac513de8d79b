// Rng: deterministic streams and rough uniformity of the derived distributions.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

#include "parkbench/core/rng.hpp"

using namespace parkbench;

TEST_CASE("the same seed gives the same stream", "[rng]") {
  Rng a(123), b(123), c(124);
  bool any_differs = false;
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t x = a.next_u64();
    REQUIRE(x == b.next_u64());
    any_differs = any_differs || x != c.next_u64();
  }
  CHECK(any_differs);
  a.reseed(123);
  Rng fresh(123);
  for (int k = 0; k < 100; ++k) REQUIRE(a.uniform() == fresh.uniform());
}

TEST_CASE("the stream is pinned: a change of generator shows up here", "[rng]") {
  Rng rng(0);
  CHECK(rng.next_u64() == 11091344671253066420ULL);
  CHECK(rng.next_u64() == 13793997310169335082ULL);
  CHECK(rng.next_u64() == 1900383378846508768ULL);
  Rng other(42);
  CHECK(other.uniform() == 0.083862971059882163);
}

TEST_CASE("state round trip continues the same stream", "[rng]") {
  Rng rng(9);
  for (int k = 0; k < 10; ++k) rng.next_u64();
  std::uint64_t saved[4];
  for (int i = 0; i < 4; ++i) saved[i] = rng.state()[i];
  const double expected = rng.normal();
  Rng restored;
  restored.set_state(saved);
  CHECK(restored.normal() == expected);
  // split() seeds an independent, reproducible stream.
  Rng p(5), q(5);
  Rng child_p(p.split()), child_q(q.split());
  CHECK(child_p.next_u64() == child_q.next_u64());
  CHECK(child_p.next_u64() != p.next_u64());
}

TEST_CASE("uniform, below and normal are roughly as advertised", "[rng]") {
  const std::uint64_t seed = 2026;
  INFO("seed " << seed);
  Rng rng(seed);
  const int n = 200000;
  std::array<int, 10> bins{};
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = rng.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    ++bins[static_cast<std::size_t>(u * 10.0)];
    sum += u;
  }
  CHECK(sum / n == Approx(0.5).margin(0.005));
  for (const int count : bins) CHECK(count == Approx(n / 10).epsilon(0.03));

  std::array<int, 7> below{};
  for (int k = 0; k < 70000; ++k) {
    const std::uint64_t v = rng.below(7);
    REQUIRE(v < 7);
    ++below[v];
  }
  for (const int count : below) CHECK(count == Approx(10000).epsilon(0.05));

  for (int k = 0; k < 1000; ++k) {
    const double v = rng.uniform(-2.0, 3.0);
    REQUIRE(v >= -2.0);
    REQUIRE(v < 3.0);
  }

  double mean = 0.0, square = 0.0;
  for (int k = 0; k < n; ++k) {
    const double z = rng.normal();
    REQUIRE(std::isfinite(z));
    mean += z;
    square += z * z;
  }
  mean /= n;
  CHECK(mean == Approx(0.0).margin(0.01));
  CHECK(square / n - mean * mean == Approx(1.0).margin(0.02));
}
