// World: out-of-bounds box and the nearest-points query, checked against brute force.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <thread>
#include <utility>
#include <vector>

#include "parkbench/core/rng.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;
using test::scenario_with_points;

namespace {

//! Reference answer: every point, filtered by range, sorted by (squared distance, index).
std::vector<int> brute_nearest(const std::vector<Point2>& pts, const Point2& p, double range,
                               int max_count) {
  std::vector<std::pair<double, int>> all;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double dx = pts[i].x - p.x, dy = pts[i].y - p.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 <= range * range) all.emplace_back(d2, static_cast<int>(i));
  }
  std::sort(all.begin(), all.end());
  std::vector<int> out;
  for (std::size_t i = 0; i < all.size() && static_cast<int>(i) < max_count; ++i)
    out.push_back(all[i].second);
  return out;
}

}  // namespace

TEST_CASE("World bounds: box of start, target and obstacles, grown by the margin", "[env][world]") {
  Scenario s = scenario_with_points({{-4.0, 2.0}, {7.0, -6.0}});
  s.obstacles.push_back({{{1.0, 9.0}, {2.0, 9.5}}});
  EnvConfig config;
  config.bounds_margin_m = 2.5;
  const World world(s, config);
  CHECK(world.bounds().min_x == Approx(-6.5));
  CHECK(world.bounds().max_x == Approx(9.5));
  CHECK(world.bounds().min_y == Approx(-8.5));
  CHECK(world.bounds().max_y == Approx(12.0));
  CHECK(world.bounds().contains({-6.4, 11.9}));
  CHECK_FALSE(world.bounds().contains({-6.6, 0.0}));
  CHECK_FALSE(world.bounds().contains({0.0, 12.1}));
  CHECK(world.scenario().name == "points");
  CHECK(world.checker().num_points() == 2);
}

TEST_CASE("World refuses a non-finite coordinate, a NaN among finite ones too", "[env][world]") {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  // A NaN between finite points: min/max over them would pass over it.
  for (const Point2& bad : {Point2{nan, 1.0}, Point2{2.0, nan}, Point2{inf, 0.0}}) {
    CHECK_THROWS_WITH(World(scenario_with_points({{-4.0, 2.0}, bad, {7.0, -6.0}}), EnvConfig{}),
                      Catch::Contains("non-finite obstacle coordinate"));
    Scenario line = scenario_with_points({{-4.0, 2.0}});
    line.obstacles.push_back({{{1.0, 9.0}, bad, {2.0, 9.5}}});
    CHECK_THROWS_WITH(World(line, EnvConfig{}), Catch::Contains("non-finite obstacle coordinate"));
  }
  Scenario start = scenario_with_points({{-4.0, 2.0}});
  start.start.heading_rad = nan;
  CHECK_THROWS_WITH(World(start, EnvConfig{}), Catch::Contains("non-finite start or target"));
}

TEST_CASE("World::nearest_points matches brute force on random clouds", "[env][world]") {
  const std::uint64_t seed = 424242;
  INFO("seed " << seed);
  Rng rng(seed);
  std::vector<Point2> pts;
  for (int i = 0; i < 600; ++i) pts.push_back({rng.uniform(-20.0, 25.0), rng.uniform(-8.0, 15.0)});
  // Exact ties: a lattice at 0.5 m puts many points at equal distances from lattice queries.
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) pts.push_back({0.5 * i, 0.5 * j});
  const World world(scenario_with_points(pts), EnvConfig{});
  std::vector<int> out;
  for (int q = 0; q < 400; ++q) {
    const Point2 p = q % 4 == 0 ? Point2{0.5 * static_cast<double>(rng.below(20)),
                                         0.5 * static_cast<double>(rng.below(20))}
                                : Point2{rng.uniform(-40.0, 45.0), rng.uniform(-30.0, 35.0)};
    const double range = rng.uniform(0.0, 15.0);
    const int max_count = 1 + static_cast<int>(rng.below(100));
    world.nearest_points(p, range, max_count, out);
    INFO("query " << q << " at (" << p.x << ", " << p.y << ") range " << range << " k "
                  << max_count);
    REQUIRE(out == brute_nearest(pts, p, range, max_count));
  }
}

TEST_CASE("World::nearest_points edge cases", "[env][world]") {
  const World world(scenario_with_points({{1.0, 0.0}, {-1.0, 0.0}, {0.0, 3.0}}), EnvConfig{});
  std::vector<int> out{7, 8, 9};
  SECTION("ties broken by index") {
    world.nearest_points({0.0, 0.0}, 5.0, 3, out);
    CHECK(out == std::vector<int>{0, 1, 2});
    world.nearest_points({0.0, 0.0}, 5.0, 1, out);
    CHECK(out == std::vector<int>{0});
  }
  SECTION("range boundary is inclusive") {
    world.nearest_points({0.0, 0.0}, 3.0, 10, out);
    CHECK(out.size() == 3);
    world.nearest_points({0.0, 0.0}, 2.999, 10, out);
    CHECK(out.size() == 2);
  }
  SECTION("far away, zero count, bad input: empty") {
    world.nearest_points({500.0, -300.0}, 12.0, 10, out);
    CHECK(out.empty());
    world.nearest_points({0.0, 0.0}, 12.0, 0, out);
    CHECK(out.empty());
    world.nearest_points({std::nan(""), 0.0}, 12.0, 5, out);
    CHECK(out.empty());
  }
  SECTION("no points at all") {
    const World empty(scenario_with_points({}), EnvConfig{});
    empty.nearest_points({0.0, 0.0}, 12.0, 10, out);
    CHECK(out.empty());
  }
}

TEST_CASE("World::nearest_points does not reallocate once sized", "[env][world]") {
  std::vector<Point2> pts;
  for (int i = 0; i < 300; ++i) pts.push_back({0.1 * i, 0.05 * i});
  const World world(scenario_with_points(pts), EnvConfig{});
  std::vector<int> out;
  out.reserve(64);
  const int* data = out.data();
  for (int i = 0; i < 200; ++i) {
    world.nearest_points({0.1 * i, 1.0}, 12.0, 64, out);
    REQUIRE(out.data() == data);
    REQUIRE(out.size() == 64);
  }
}

TEST_CASE("World shared between threads gives the same answers", "[env][world]") {
  Rng rng(99);
  std::vector<Point2> pts;
  for (int i = 0; i < 2000; ++i)
    pts.push_back({rng.uniform(-30.0, 30.0), rng.uniform(-30.0, 30.0)});
  const World world(scenario_with_points(pts), EnvConfig{});
  std::vector<Point2> queries;
  for (int i = 0; i < 300; ++i)
    queries.push_back({rng.uniform(-30.0, 30.0), rng.uniform(-30.0, 30.0)});
  auto run = [&](std::vector<std::vector<int>>& results) {
    std::vector<int> out;
    for (const Point2& q : queries) {
      world.nearest_points(q, 12.0, 64, out);
      results.push_back(out);
    }
  };
  std::vector<std::vector<int>> a, b, c;
  std::thread ta(run, std::ref(a)), tb(run, std::ref(b));
  run(c);
  ta.join();
  tb.join();
  CHECK(a == c);
  CHECK(b == c);
}

TEST_CASE("World::nearest_points on real ParkBench scenes", "[env][world][data]") {
  const auto files = test::real_scene_files();
  REQUIRE(!files.empty());
  Rng rng(2024);
  std::vector<int> out;
  for (std::size_t f = 0; f < files.size(); f += 5) {
    const Scenario s = load_scenario(files[f]);
    const World world(s, EnvConfig{});
    INFO(files[f]);
    for (int q = 0; q < 40; ++q) {
      const double t = rng.uniform();
      const Point2 p{s.start.x + t * (s.target.x - s.start.x) + rng.uniform(-3.0, 3.0),
                     s.start.y + t * (s.target.y - s.start.y) + rng.uniform(-3.0, 3.0)};
      world.nearest_points(p, 12.0, 64, out);
      REQUIRE(out == brute_nearest(s.obstacle_points, p, 12.0, 64));
    }
  }
}

TEST_CASE("make_worlds builds one world per scenario", "[env][world]") {
  const std::vector<Scenario> scenarios{scenario_with_points({{1.0, 1.0}}),
                                        scenario_with_points({{2.0, 2.0}, {3.0, 3.0}})};
  const WorldSet worlds = make_worlds(scenarios, EnvConfig{});
  REQUIRE(worlds.size() == 2);
  CHECK(worlds[1]->scenario().obstacle_points.size() == 2);
}
