// CollisionChecker: hand-built geometry, edge cases, and the grid index against the Boost
// brute force on random poses in the 51 real ParkBench scenes.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/collision_brute_force.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {

Polyline line(Point2 a, Point2 b) { return Polyline{{a, b}}; }

CollisionChecker one_segment(Point2 a, Point2 b, const CollisionConfig& config = {},
                             const VehicleParams& vehicle = {}) {
  return CollisionChecker({line(a, b)}, {}, vehicle, config);
}

//! Both answers for a pose; the test fails if they disagree.
bool both(const CollisionChecker& checker, const Pose& pose) {
  const bool fast = checker.collides(pose);
  REQUIRE(fast == checker.collides_brute_force(pose));
  return fast;
}

//! A vehicle whose numbers are exact in binary, so that boundary contact is exact too:
//! centre 1 m ahead of the rear axle, half length 2, half width 1.
VehicleParams binary_vehicle() {
  VehicleParams v;
  v.wheelbase = 2.5;
  v.rear_overhang = 1.0;
  v.front_overhang = 3.0;
  v.length = 4.0;
  v.width = 2.0;
  v.crop_l = 0.5;
  v.crop_w = 0.25;
  return v;
}

}  // namespace

TEST_CASE("hand-built segments and points against the paper footprint", "[collision]") {
  const Pose origin{};
  CHECK(both(one_segment({1.0, -5.0}, {1.0, 5.0}), origin));        // through the middle
  CHECK(both(one_segment({0.0, 0.0}, {1.0, 0.5}), origin));         // fully inside
  CHECK_FALSE(both(one_segment({-3.0, 1.2}, {6.0, 1.2}), origin));  // alongside, 0.2 m off
  CHECK_FALSE(both(one_segment({4.0, -5.0}, {4.0, 5.0}), origin));  // 75 mm ahead of the bumper
  CHECK(both(one_segment({3.9, -5.0}, {3.9, 5.0}), origin));        // 25 mm behind it

  const VehicleParams vehicle;
  auto with_point = [&](Point2 p) { return CollisionChecker({}, {p}, vehicle); };
  CHECK(both(with_point({2.0, 0.5}), origin));
  CHECK_FALSE(both(with_point({2.0, 1.001}), origin));
  CHECK_FALSE(both(with_point({-1.03, 0.0}), origin));  // 5 mm behind the rear bumper
  CHECK(both(with_point({-1.02, 0.0}), origin));
}

TEST_CASE("a cropped corner: 1 mm outside its chamfer is free, 1 mm inside collides",
          "[collision]") {
  const Footprint footprint;
  const auto& v = footprint.vertices_local();
  // Odd edges (1, 3, 5, 7) are the four chamfers. A short segment parallel to each, 1 mm
  // outside, lies inside the uncropped rectangle: only the crop makes it collision-free.
  const Pose poses[] = {{0.0, 0.0, 0.0}, {12.5, -3.25, 2.2}, {-40.0, 17.0, -1.1}};
  for (const Pose& pose : poses) {
    for (int e = 1; e < Footprint::kNumVertices; e += 2) {
      const Point2 a = v[e], b = v[(e + 1) % Footprint::kNumVertices];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      const Point2 dir{(b.x - a.x) / len, (b.y - a.y) / len};
      const Point2 normal{dir.y, -dir.x};  // outward for a counter-clockwise polygon
      const Point2 mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
      for (const double offset : {+1e-3, -1e-3}) {
        const Point2 p{mid.x + offset * normal.x - 0.1 * dir.x,
                       mid.y + offset * normal.y - 0.1 * dir.y};
        const Point2 q{mid.x + offset * normal.x + 0.1 * dir.x,
                       mid.y + offset * normal.y + 0.1 * dir.y};
        for (const Point2& end : {p, q})  // inside the uncropped rectangle
          REQUIRE((end.x > -1.025 && end.x < 3.925 && std::abs(end.y) < 1.0));
        const auto checker = one_segment(to_world(pose, p), to_world(pose, q));
        INFO("edge " << e << " offset " << offset << " heading " << pose.heading_rad);
        CHECK(both(checker, pose) == (offset < 0.0));
        // The same as a point obstacle at the segment's midpoint.
        const CollisionChecker point(
            {}, {to_world(pose, {mid.x + offset * normal.x, mid.y + offset * normal.y})},
            VehicleParams{});
        CHECK(both(point, pose) == (offset < 0.0));
      }
    }
  }
}

TEST_CASE("boundary contact counts as a collision", "[collision]") {
  // binary_vehicle(): rear-axle frame box [-1, 3] x [-1, 1], chamfer (3, 0.75)-(2.5, 1).
  const VehicleParams vehicle = binary_vehicle();
  const Pose origin{};
  auto seg = [&](Point2 a, Point2 b) { return one_segment(a, b, {}, vehicle); };
  CHECK(both(seg({3.0, 0.75}, {5.0, 0.75}), origin));                   // ends on a vertex
  CHECK(both(seg({0.0, 1.0}, {0.0, 4.0}), origin));                     // ends on the left side
  CHECK(both(seg({-5.0, -1.0}, {5.0, -1.0}), origin));                  // along the right side
  CHECK(both(seg({3.0, 0.75}, {2.5, 1.0}), origin));                    // is the chamfer
  CHECK_FALSE(both(seg({3.0, 1.0}, {3.5, 1.5}), origin));               // the cropped-away corner
  CHECK(both(CollisionChecker({}, {{2.75, 0.875}}, vehicle), origin));  // chamfer midpoint
  CHECK_FALSE(both(CollisionChecker({}, {{3.0, 1.0}}, vehicle), origin));
}

TEST_CASE("the safety margin grows the footprint", "[collision]") {
  const Pose origin{};
  const Point2 a{-3.0, 1.05}, b{6.0, 1.05};  // 50 mm left of the side
  CHECK_FALSE(both(one_segment(a, b, {1.0, 0.0}), origin));
  CHECK_FALSE(both(one_segment(a, b, {1.0, 0.04}), origin));
  CHECK(both(one_segment(a, b, {1.0, 0.06}), origin));
  // Chamfers move out by the margin along their normal too.
  const Footprint footprint;
  const Point2 v3 = footprint.vertices_local()[3], v4 = footprint.vertices_local()[4];
  const double len = std::hypot(v4.x - v3.x, v4.y - v3.y);
  const Point2 n{(v4.y - v3.y) / len, -(v4.x - v3.x) / len};
  const Point2 mid{0.5 * (v3.x + v4.x) + 0.05 * n.x, 0.5 * (v3.y + v4.y) + 0.05 * n.y};
  CHECK_FALSE(both(CollisionChecker({}, {mid}, VehicleParams{}, {1.0, 0.04}), origin));
  CHECK(both(CollisionChecker({}, {mid}, VehicleParams{}, {1.0, 0.06}), origin));
}

TEST_CASE("edge cases: non-finite poses, empty sets, degenerate and far obstacles", "[collision]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const CollisionChecker empty({}, {}, VehicleParams{});
  CHECK_FALSE(empty.collides({0.0, 0.0, 0.0}));
  CHECK_FALSE(empty.collides_brute_force({0.0, 0.0, 0.0}));
  CHECK(empty.collides({nan, 0.0, 0.0}));
  CHECK(empty.collides({0.0, inf, 0.0}));
  CHECK(empty.collides({0.0, 0.0, nan}));
  CHECK(empty.collides_brute_force({0.0, 0.0, inf}));
  CHECK_FALSE(empty.collides({1e300, -1e300, 0.0}));

  // Zero-length segments and single-node polylines act as points.
  CollisionChecker degenerate({line({1.0, 0.5}, {1.0, 0.5}), Polyline{{{8.0, 0.0}}}}, {},
                              VehicleParams{});
  CHECK(degenerate.num_segments() == 2);
  CHECK(both(degenerate, {0.0, 0.0, 0.0}));
  CHECK_FALSE(both(degenerate, {-5.0, 0.0, 0.0}));
  CHECK(both(degenerate, {6.0, 0.0, 0.0}));

  // A stray obstacle far away (hashed grid) and one very long edge (kept out of the grid).
  std::vector<Polyline> lines{line({0.0, -3.0}, {10.0, -3.0}), line({-5e5, 40.0}, {5e5, 40.0})};
  const CollisionChecker far(lines, {{2e6, -3e6}, {3.0, 2.0}}, VehicleParams{});
  CHECK(both(far, {2e6, -3e6, 0.3}));
  CHECK(both(far, {1234.5, 40.5, 1.0}));
  CHECK(both(far, {1.0, -2.5, 0.0}));
  CHECK_FALSE(both(far, {1.0, 6.0, 0.0}));
  Rng rng(7);
  for (int k = 0; k < 2000; ++k) {
    const Pose pose{rng.uniform(-5.0, 15.0), rng.uniform(-8.0, 45.0), rng.uniform(-kPi, kPi)};
    REQUIRE(far.collides(pose) == far.collides_brute_force(pose));
  }

  // A plain rectangle (no crops), with and without a margin, on a random wall pattern.
  VehicleParams box;
  box.crop_l = box.crop_w = 0.0;
  std::vector<Polyline> walls;
  std::vector<Point2> posts;
  for (int k = 0; k < 40; ++k) {
    const Point2 a{rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)};
    walls.push_back(line(a, {a.x + rng.uniform(-2.0, 2.0), a.y + rng.uniform(-2.0, 2.0)}));
    posts.push_back({rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)});
  }
  for (const double margin : {0.0, 0.3}) {
    const CollisionChecker plain(walls, posts, box, {0.7, margin});
    for (int k = 0; k < 2000; ++k) {
      const Pose pose{rng.uniform(-12.0, 12.0), rng.uniform(-12.0, 12.0), rng.uniform(-kPi, kPi)};
      REQUIRE(plain.collides(pose) == plain.collides_brute_force(pose));
    }
  }
  STATIC_REQUIRE(noexcept(far.collides(Pose{})));

  // Moving keeps the index.
  CollisionChecker moved = std::move(degenerate);
  CHECK(moved.collides({0.0, 0.0, 0.0}));
}

TEST_CASE("bad configuration and obstacles are rejected with the field named", "[collision]") {
  const VehicleParams vehicle;
  REQUIRE_THROWS_WITH(CollisionChecker({}, {}, vehicle, {0.0, 0.0}),
                      Catch::Contains("cell_size_m = 0"));
  REQUIRE_THROWS_WITH(CollisionChecker({}, {}, vehicle, {1.0, -0.5}),
                      Catch::Contains("safety_margin_m = -0.5"));
  REQUIRE_THROWS_WITH(CollisionChecker({line({0.0, 0.0}, {std::nan(""), 1.0})}, {}, vehicle),
                      Catch::Contains("polylines[0].nodes[1]"));
  REQUIRE_THROWS_WITH(CollisionChecker({}, {{0.0, 0.0}, {1e12, 0.0}}, vehicle),
                      Catch::Contains("points[1]"));
  VehicleParams bad = vehicle;
  bad.width = -1.0;
  REQUIRE_THROWS_WITH(CollisionChecker({}, {}, bad), Catch::Contains("width"));
}

namespace {

struct Counts {
  std::size_t hits{0}, misses{0};
};

//! Random poses around the scene and near its obstacles; every answer checked against Boost.
Counts compare_on_scene(const Scenario& scene, const CollisionConfig& config, Rng& rng,
                        int num_poses) {
  const CollisionChecker checker(scene, VehicleParams{}, config);
  Counts counts;
  for (int k = 0; k < num_poses; ++k) {
    Pose pose;
    if (k % 2 == 0 || scene.obstacle_points.empty()) {
      const Pose& anchor = (k % 4 == 0) ? scene.start : scene.target;
      pose = {anchor.x + rng.uniform(-15.0, 15.0), anchor.y + rng.uniform(-15.0, 15.0),
              rng.uniform(-kPi, kPi)};
    } else {
      // Rear axle 0-4 m from an obstacle point: the footprint often just touches it.
      const Point2& p = scene.obstacle_points[rng.below(scene.obstacle_points.size())];
      pose = {p.x + rng.uniform(-4.0, 4.0), p.y + rng.uniform(-4.0, 4.0), rng.uniform(-kPi, kPi)};
    }
    const bool fast = checker.collides(pose);
    if (fast != checker.collides_brute_force(pose)) {
      FAIL_CHECK(scene.name << ": pose (" << pose.x << ", " << pose.y << ", " << pose.heading_rad
                            << ") fast " << fast << " brute force " << !fast);
    }
    (fast ? counts.hits : counts.misses)++;
  }
  return counts;
}

}  // namespace

TEST_CASE("grid index agrees with the Boost brute force on the real scenes", "[collision]") {
  const auto files = test::real_scene_files();
  REQUIRE(!files.empty());
  const std::uint64_t seed = 20261214;
  std::cout << "collision property test: seed " << seed << '\n';
  Rng rng(seed);
  Counts total;
  std::size_t start_hits = 0, target_hits = 0;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const Scenario scene = load_scenario(files[f]);
    // Vary the index resolution and the margin across scenes: answers must not depend on them.
    CollisionConfig config;
    config.cell_size_m = (f % 3 == 0) ? 1.0 : (f % 3 == 1) ? 0.37 : 2.5;
    config.safety_margin_m = (f % 4 == 3) ? 0.15 : 0.0;
    const Counts counts = compare_on_scene(scene, config, rng, 1000);
    total.hits += counts.hits;
    total.misses += counts.misses;

    const CollisionChecker exact(scene, VehicleParams{});
    start_hits += exact.collides(scene.start) ? 1 : 0;
    CHECK(exact.collides(scene.start) == exact.collides_brute_force(scene.start));
    INFO(scene.name << ": the loader clears the target footprint");
    CHECK_FALSE(exact.collides(scene.target));
    CHECK_FALSE(exact.collides_brute_force(scene.target));
    target_hits += exact.collides(scene.target) ? 1 : 0;
  }
  std::cout << "collision property test: " << total.hits << " colliding, " << total.misses
            << " free poses; starts colliding " << start_hits << "/" << files.size() << ", targets "
            << target_hits << "/" << files.size() << "\n";
  const std::size_t n = total.hits + total.misses;
  CHECK(total.hits > n / 5);
  CHECK(total.misses > n / 5);
}
