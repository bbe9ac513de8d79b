// Angle helpers and frame changes of pose.hpp.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "parkbench/core/pose.hpp"
#include "parkbench/core/rng.hpp"

using namespace parkbench;

TEST_CASE("normalize_angle wraps into [-pi, pi]", "[pose]") {
  CHECK(normalize_angle(0.0) == 0.0);
  CHECK(normalize_angle(kPi) == kPi);
  CHECK(normalize_angle(-kPi) == -kPi);
  CHECK(normalize_angle(2.0 * kPi + 0.1) == Approx(0.1).margin(1e-12));
  CHECK(normalize_angle(-2.0 * kPi - 0.1) == Approx(-0.1).margin(1e-12));
  CHECK(normalize_angle(kPi + 0.25) == Approx(-kPi + 0.25).margin(1e-12));
  CHECK(normalize_angle(-kPi - 0.25) == Approx(kPi - 0.25).margin(1e-12));
  CHECK(std::abs(normalize_angle(3.0 * kPi)) == Approx(kPi).margin(1e-12));
  CHECK(normalize_angle(-7.0) == Approx(-7.0 + 2.0 * kPi).margin(1e-12));
  const std::uint64_t seed = 11;
  Rng rng(seed);
  for (int k = 0; k < 1000; ++k) {
    const double a = rng.uniform(-1e4, 1e4);
    const double w = normalize_angle(a);
    INFO("seed " << seed << " angle " << a);
    REQUIRE(w >= -kPi);
    REQUIRE(w <= kPi);
    // Same direction: differs by a whole number of turns.
    const double turns = (a - w) / (2.0 * kPi);
    REQUIRE(turns == Approx(std::round(turns)).margin(1e-9));
  }
}

TEST_CASE("angle_diff is the signed shortest difference", "[pose]") {
  CHECK(angle_diff(0.1, -0.1) == Approx(0.2).margin(1e-15));
  CHECK(angle_diff(kPi - 0.1, -kPi + 0.1) == Approx(-0.2).margin(1e-12));
  CHECK(angle_diff(-kPi + 0.1, kPi - 0.1) == Approx(0.2).margin(1e-12));
  CHECK(angle_diff(1.0, 1.0) == 0.0);
  CHECK(deg_to_rad(180.0) == kPi);
  CHECK(rad_to_deg(kPi / 2.0) == Approx(90.0).margin(1e-12));
}

TEST_CASE("to_local and to_world are inverse frame changes", "[pose]") {
  const Pose frame{1.0, 2.0, kPi / 2.0};
  const Point2 local = to_local(frame, {1.0, 3.0});  // one metre ahead of a car facing +y
  CHECK(local.x == Approx(1.0).margin(1e-12));
  CHECK(local.y == Approx(0.0).margin(1e-12));
  const Point2 left = to_local(frame, {0.0, 2.0});  // -x is the car's left
  CHECK(left.x == Approx(0.0).margin(1e-12));
  CHECK(left.y == Approx(1.0).margin(1e-12));

  const std::uint64_t seed = 12;
  Rng rng(seed);
  for (int k = 0; k < 1000; ++k) {
    const Pose f{rng.uniform(-100.0, 100.0), rng.uniform(-100.0, 100.0), rng.uniform(-kPi, kPi)};
    const Point2 p{rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0)};
    const Point2 back = to_world(f, to_local(f, p));
    INFO("seed " << seed << " sample " << k);
    REQUIRE(back.x == Approx(p.x).margin(1e-9));
    REQUIRE(back.y == Approx(p.y).margin(1e-9));
    const Point2 q = to_local(f, p);  // distances are kept
    REQUIRE(std::hypot(q.x, q.y) == Approx(std::hypot(p.x - f.x, p.y - f.y)).margin(1e-9));
  }
}

TEST_CASE("is_finite flags any non-finite component", "[pose]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(is_finite(Pose{1.0, 2.0, 3.0}));
  CHECK_FALSE(is_finite(Pose{nan, 0.0, 0.0}));
  CHECK_FALSE(is_finite(Pose{0.0, inf, 0.0}));
  CHECK_FALSE(is_finite(Pose{0.0, 0.0, -inf}));
  CHECK(is_finite(Point2{-1.0, 1e300}));
  CHECK_FALSE(is_finite(Point2{nan, 0.0}));
  CHECK_FALSE(is_finite(Point2{0.0, -inf}));
}
