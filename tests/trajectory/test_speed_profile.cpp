// The double-S speed profile against values worked out by hand (Biagiotti & Melchiorri sec. 3.4
// with zero boundary speeds): a long segment that cruises, one too short to reach the speed
// limit, and one too short to reach the acceleration limit.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/trajectory/speed_profile.hpp"

using parkbench::trajectory::SpeedProfile;

TEST_CASE("speed profile: a long segment accelerates, cruises and brakes", "[trajectory][speed]") {
  // L = 10 m, V = 2 m/s, A = 1 m/s^2, J = 2 m/s^3: Tj = A/J = 0.5 s, Ta = V/A + Tj = 2.5 s; the
  // two ramps cover V Ta = 5 m, so it cruises 5 m (2.5 s): T = 7.5 s.
  const SpeedProfile p(10.0, 2.0, 1.0, 2.0);
  CHECK(p.duration_s() == Approx(7.5));
  CHECK(p.peak_speed_mps() == Approx(2.0));
  auto at = [&](double t) { return p.at(t); };
  // End of the first jerk phase: s = J t^3 / 6, v = J t^2 / 2, a = J t.
  CHECK(at(0.5).s_m == Approx(2.0 * 0.125 / 6.0));
  CHECK(at(0.5).v_mps == Approx(0.25));
  CHECK(at(0.5).a_mps2 == Approx(1.0));
  // Constant acceleration from 0.5 to 2.0 s: v = 0.25 + (t - 0.5).
  CHECK(at(1.5).v_mps == Approx(1.25));
  CHECK(at(1.5).a_mps2 == Approx(1.0));
  CHECK(at(2.5).v_mps == Approx(2.0));
  CHECK(at(2.5).a_mps2 == Approx(0.0).margin(1e-12));
  CHECK(at(2.5).s_m == Approx(2.5));   // mean speed V / 2 over Ta
  CHECK(at(3.75).s_m == Approx(5.0));  // halfway in time and in space, by symmetry
  CHECK(at(5.0).s_m == Approx(7.5));
  CHECK(at(6.0).a_mps2 == Approx(-1.0));
  CHECK(at(7.5).s_m == Approx(10.0));
  CHECK(at(7.5).v_mps == Approx(0.0).margin(1e-12));
  CHECK(at(100.0).s_m == 10.0);
  CHECK(at(-1.0).s_m == 0.0);
}

TEST_CASE("speed profile: short segments peak below the speed limit", "[trajectory][speed]") {
  // L = 1 m: V Ta = 5 m > L, so the peak solves v^2 / A + v A / J = L:
  // v = (-A^2/J + sqrt(A^4/J^2 + 4 A L)) / 2 = (-0.5 + sqrt(4.25)) / 2 = 0.780776 >= A^2/J.
  const SpeedProfile p(1.0, 2.0, 1.0, 2.0);
  const double v = 0.5 * (-0.5 + std::sqrt(4.25));
  CHECK(p.peak_speed_mps() == Approx(v));
  CHECK(p.duration_s() == Approx(2.0 * (v / 1.0 + 0.5)));
  CHECK(p.at(0.5 * p.duration_s()).v_mps == Approx(v));
  CHECK(p.at(0.5 * p.duration_s()).s_m == Approx(0.5));
  CHECK(p.at(p.duration_s()).s_m == Approx(1.0));

  // L = 0.1 m: the acceleration never reaches A either: 2 v^1.5 / sqrt(J) = L,
  // v = (L^2 J / 4)^(1/3) = 0.171, Tj = sqrt(v / J), T = 4 Tj.
  const SpeedProfile q(0.1, 2.0, 1.0, 2.0);
  const double vq = std::cbrt(0.01 * 2.0 / 4.0);
  CHECK(q.peak_speed_mps() == Approx(vq));
  CHECK(q.duration_s() == Approx(4.0 * std::sqrt(vq / 2.0)));
  CHECK(q.at(q.duration_s() * 0.25).a_mps2 == Approx(2.0 * std::sqrt(vq / 2.0)));
  CHECK(q.at(q.duration_s() * 0.25).a_mps2 < 1.0);
  CHECK(q.at(q.duration_s()).s_m == Approx(0.1));
}

TEST_CASE("speed profile: limits hold at every instant", "[trajectory][speed]") {
  for (const double length : {0.05, 0.3, 2.0, 7.0, 30.0}) {
    const SpeedProfile p(length, 1.5, 0.8, 1.7);
    double last_a = 0.0, last_s = 0.0;
    const double dt = 4e-3;
    for (double t = dt; t <= p.duration_s() + dt; t += dt) {
      const auto x = p.at(t);
      CHECK(x.v_mps <= 1.5 + 1e-9);
      CHECK(std::abs(x.a_mps2) <= 0.8 + 1e-9);
      CHECK(std::abs(x.a_mps2 - last_a) <= 1.7 * dt + 1e-9);
      CHECK(x.s_m >= last_s - 1e-12);  // never backwards
      last_a = x.a_mps2;
      last_s = x.s_m;
    }
    CHECK(p.at(p.duration_s()).s_m == Approx(length));
  }
  CHECK(SpeedProfile(0.0, 1.0, 1.0, 1.0).duration_s() == 0.0);
  REQUIRE_THROWS_WITH(SpeedProfile(1.0, 0.0, 1.0, 1.0),
                      Catch::Contains("SpeedProfile.max_speed_mps = 0"));
  REQUIRE_THROWS_WITH(SpeedProfile(-1.0, 1.0, 1.0, 1.0),
                      Catch::Contains("SpeedProfile.length_m = -1"));
}
