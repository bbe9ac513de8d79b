// Lidar-like point selection: fast_atan2, angular_sector and World::sector_points against
// brute force, and the Sectors observation on real scenes.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "parkbench/core/rng.hpp"
#include "parkbench/env/angular_sector.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/env/world.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;
using test::scenario_with_points;

namespace {

constexpr double kTwoPi = 6.283185307179586;

//! Reference answer: every point in range of p, binned by angular_sector around the centre in
//! the heading's frame, the nearest (then the smaller index) kept, in sector order.
std::vector<int> brute_sectors(const std::vector<Point2>& pts, const Point2& p,
                               const Point2& center, double heading, double range, int sectors) {
  std::vector<std::pair<double, int>> best(static_cast<std::size_t>(sectors),
                                           {std::numeric_limits<double>::infinity(), -1});
  const double c = std::cos(heading), s = std::sin(heading);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double px = pts[i].x - p.x, py = pts[i].y - p.y;
    if (px * px + py * py > range * range) continue;
    const double dx = pts[i].x - center.x, dy = pts[i].y - center.y;
    const std::pair<double, int> cand{dx * dx + dy * dy, static_cast<int>(i)};
    auto& slot =
        best[static_cast<std::size_t>(angular_sector(c * dx + s * dy, -s * dx + c * dy, sectors))];
    if (slot.second < 0 || cand < slot) slot = cand;
  }
  std::vector<int> out;
  for (const auto& b : best)
    if (b.second >= 0) out.push_back(b.second);
  return out;
}

}  // namespace

TEST_CASE("fast_atan2 agrees with std::atan2 to 2e-5 rad everywhere", "[env][sectors]") {
  Rng rng(77);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = rng.uniform(-10.0, 10.0), y = rng.uniform(-10.0, 10.0);
    worst = std::max(worst, std::abs(fast_atan2(y, x) - std::atan2(y, x)));
  }
  CHECK(worst < 2e-5);
  CHECK(fast_atan2(0.0, 0.0) == 0.0);
  CHECK(fast_atan2(0.0, -1.0) == Approx(M_PI));
  CHECK(fast_atan2(1.0, 0.0) == Approx(M_PI / 2));
  CHECK(fast_atan2(-1.0, 0.0) == Approx(-M_PI / 2));
}

// The implementation before it became branch-free (so that the point loop vectorises): the new
// one must give the same bits, or every sector observation of a trained policy would change.
namespace {
double branchy_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay);
  if (hi == 0.0) return 0.0;
  const double z = std::min(ax, ay) / hi, z2 = z * z;
  double a =
      z * (0.9998660 + z2 * (-0.3302995 + z2 * (0.1801410 + z2 * (-0.0851330 + z2 * 0.0208351))));
  if (ay > ax) a = 1.5707963267948966 - a;
  if (x < 0.0) a = 3.141592653589793 - a;
  return y < 0.0 ? -a : a;
}
}  // namespace

TEST_CASE("fast_atan2 is bit for bit the branchy original", "[env][sectors]") {
  Rng rng(2026);
  const double special[] = {0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 3.5, -3.5, 1e6, -1e6};
  for (double y : special)
    for (double x : special) REQUIRE(fast_atan2(y, x) == branchy_atan2(y, x));
  for (int i = 0; i < 1000000; ++i) {
    const double scale = std::pow(10.0, rng.uniform(-3.0, 3.0));
    const double x = scale * rng.uniform(-1.0, 1.0), y = scale * rng.uniform(-1.0, 1.0);
    const double a = fast_atan2(y, x), b = branchy_atan2(y, x);
    if (std::memcmp(&a, &b, sizeof a) != 0)
      FAIL("fast_atan2(" << y << ", " << x << ") = " << a << ", was " << b);
    const double d = rng.uniform(-1.0, 1.0);  // |x| == |y|: the mirror test's tie
    REQUIRE(fast_atan2(d, d) == branchy_atan2(d, d));
    REQUIRE(fast_atan2(-d, d) == branchy_atan2(-d, d));
  }
}

TEST_CASE("angular_sector splits the circle into equal counter-clockwise sectors",
          "[env][sectors]") {
  const int n = 8;
  for (int k = 0; k < n; ++k) {
    const double a = (k + 0.5) * kTwoPi / n;  // sector middles: far from any edge
    CHECK(angular_sector(std::cos(a), std::sin(a), n) == k);
  }
  CHECK(angular_sector(1.0, -1e-12, n) == n - 1);  // just below +x wraps to the last sector
  CHECK(angular_sector(1.0, 0.0, n) == 0);
  CHECK(angular_sector(0.0, 0.0, n) == 0);
  // Away from sector edges the sector is the exact one.
  Rng rng(5);
  for (int i = 0; i < 10000; ++i) {
    const double a = rng.uniform(0.0, kTwoPi);
    const double frac = a * 64 / kTwoPi - std::floor(a * 64 / kTwoPi);
    if (frac < 1e-3 || frac > 1 - 1e-3) continue;
    REQUIRE(angular_sector(3.0 * std::cos(a), 3.0 * std::sin(a), 64) ==
            static_cast<int>(a * 64 / kTwoPi));
  }
}

TEST_CASE("World::sector_points matches brute force on random clouds", "[env][sectors]") {
  const std::uint64_t seed = 99173;
  INFO("seed " << seed);
  Rng rng(seed);
  std::vector<Point2> pts;
  for (int i = 0; i < 800; ++i) pts.push_back({rng.uniform(-20.0, 25.0), rng.uniform(-8.0, 15.0)});
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) pts.push_back({0.5 * i, 0.5 * j});  // exact distance ties
  const World world(scenario_with_points(pts), EnvConfig{});
  std::vector<int> out;
  for (int q = 0; q < 400; ++q) {
    const Point2 p{rng.uniform(-30.0, 35.0), rng.uniform(-20.0, 25.0)};
    const double heading = rng.uniform(-M_PI, M_PI);
    const Point2 center{p.x + 1.45 * std::cos(heading), p.y + 1.45 * std::sin(heading)};
    const double range = rng.uniform(0.0, 15.0);
    const int sectors = 1 + static_cast<int>(rng.below(100));
    world.sector_points(p, center, heading, range, sectors, out);
    INFO("query " << q << " at (" << p.x << ", " << p.y << ") range " << range << " sectors "
                  << sectors);
    REQUIRE(out == brute_sectors(pts, p, center, heading, range, sectors));
    REQUIRE(static_cast<int>(out.size()) <= sectors);
  }
}

TEST_CASE("World::sector_points matches brute force for points on the sector edges",
          "[env][sectors]") {
  // The point loop sorts points into sectors in single precision and leaves those near an edge
  // to the double-precision angle: points placed on the edges (and 1e-7 .. 1e-4 rad beside them)
  // are where the two could disagree.
  Rng rng(4242);
  for (const int sectors : {1, 2, 3, 7, 64, 360, 1000, 5000, 40000}) {
    const Point2 center{0.3, -0.2};
    const double heading = rng.uniform(-M_PI, M_PI);
    std::vector<Point2> pts;
    for (int i = 0; i < 3000; ++i) {
      const int k = static_cast<int>(rng.below(static_cast<std::uint64_t>(sectors)));
      const double offsets[] = {0.0, 1e-7, -1e-7, 1e-5, -1e-5, 1e-4, -1e-4};
      const double a = heading + k * kTwoPi / sectors + offsets[rng.below(7)];
      const double r = rng.uniform(0.05, 11.0);
      pts.push_back({center.x + r * std::cos(a), center.y + r * std::sin(a)});
    }
    const World world(scenario_with_points(pts), EnvConfig{});
    std::vector<int> out;
    INFO("sectors " << sectors);
    world.sector_points(center, center, heading, 12.0, sectors, out);
    REQUIRE(out == brute_sectors(pts, center, center, heading, 12.0, sectors));
  }
}

TEST_CASE("World::sector_points sees both sides where nearest_points sees one", "[env][sectors]") {
  // Two walls 3.8 m apart, 0.1 m point spacing, the car 0.3 m from the left one: its 64 nearest
  // points span only 3.2 m of that wall, all nearer than the right wall.
  std::vector<Point2> pts;
  for (int i = 0; i <= 100; ++i) {
    pts.push_back({-5.0 + 0.1 * i, 0.3});   // left wall
    pts.push_back({-5.0 + 0.1 * i, -3.5});  // right wall
  }
  const World world(scenario_with_points(pts), EnvConfig{});
  std::vector<int> nearest, sectors;
  world.nearest_points({0.0, 0.0}, 12.0, 64, nearest);
  world.sector_points({0.0, 0.0}, {1.45, 0.0}, 0.0, 12.0, 64, sectors);
  auto count_right = [&](const std::vector<int>& ids) {
    int n = 0;
    for (int id : ids) n += pts[static_cast<std::size_t>(id)].y < 0.0;
    return n;
  };
  CHECK(count_right(nearest) == 0);  // 64 nearest: all on the left wall
  CHECK(count_right(sectors) >= 20);
  CHECK(static_cast<int>(sectors.size()) - count_right(sectors) >= 20);
}

TEST_CASE("World::sector_points edge cases", "[env][sectors]") {
  const World world(scenario_with_points({{1.0, 0.0}, {2.0, 0.0}, {0.0, 3.0}}), EnvConfig{});
  std::vector<int> out{7, 8, 9};
  world.sector_points({0.0, 0.0}, {0.0, 0.0}, 0.0, 5.0, 4, out);
  CHECK(out == std::vector<int>{0, 2});  // sector 0 keeps the nearer of the two
  world.sector_points({0.0, 0.0}, {0.0, 0.0}, 0.0, 1.5, 4, out);
  CHECK(out == std::vector<int>{0});  // range is measured from p
  world.sector_points({500.0, -300.0}, {500.0, -300.0}, 0.0, 12.0, 64, out);
  CHECK(out.empty());
  world.sector_points({0.0, 0.0}, {0.0, 0.0}, std::nan(""), 12.0, 64, out);
  CHECK(out.empty());
  world.sector_points({0.0, 0.0}, {0.0, 0.0}, 0.0, 12.0, 0, out);
  CHECK(out.empty());
  const World empty(scenario_with_points({}), EnvConfig{});
  empty.sector_points({0.0, 0.0}, {0.0, 0.0}, 0.0, 12.0, 64, out);
  CHECK(out.empty());
}

TEST_CASE("Sectors observation on real scenes equals brute force", "[env][sectors][data]") {
  const auto files = test::real_scene_files();
  REQUIRE(!files.empty());
  EnvConfig config;
  config.observation.selection = PointSelection::Sectors;
  Rng rng(31);
  for (std::size_t f = 0; f < files.size(); f += 7) {
    const Scenario s = load_scenario(files[f]);
    const WorldSet worlds = make_worlds({s}, config);
    ParkingEnv env(worlds, config);
    StepResult r;
    env.reset(std::uint64_t{3}, {}, r);
    INFO(files[f]);
    for (int step = 0; step < 30; ++step) {
      const Pose ego = env.state().pose;
      const std::vector<int> expected = brute_sectors(
          s.obstacle_points, {ego.x, ego.y}, geometric_center(ego, config.vehicle), ego.heading_rad,
          config.observation.sensing_range_m, config.observation.max_points);
      REQUIRE(env.observed_point_indices() == expected);
      int valid = 0;
      for (float m : r.observation.mask) valid += m > 0.5f;
      REQUIRE(valid == static_cast<int>(expected.size()));
      const int action = static_cast<int>(rng.below(8));
      env.step(&action, r);
      if (r.terminated || r.truncated) break;
    }
  }
}
