// footprint_clearance: hand values, the edge cases, and against the collision checker's grown
// footprint on random poses of the scenes.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "parkbench/core/clearance.hpp"
#include "parkbench/core/collision.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {
Scenario with_points(std::vector<Point2> points) {
  Scenario s;
  s.obstacle_points = std::move(points);
  return s;
}
}  // namespace

TEST_CASE("footprint clearance: hand values and edge cases", "[clearance]") {
  const VehicleParams v;
  const Pose origin{0.0, 0.0, 0.0};
  // Straight ahead of the front bumper and straight beside the car: plain distances.
  CHECK(footprint_clearance(with_points({{v.front_overhang + 0.5, 0.0}}), v, origin) ==
        Approx(0.5));
  CHECK(footprint_clearance(with_points({{0.0, -0.5 * v.width - 0.3}}), v, origin) == Approx(0.3));
  // The same car turned a quarter and moved: the point 0.25 m behind its rear bumper.
  const Pose turned{5.0, 2.0, kPi / 2.0};
  CHECK(footprint_clearance(with_points({{5.0, 2.0 - v.rear_overhang - 0.25}}), v, turned) ==
        Approx(0.25));
  // The nearest of several, points and polylines alike.
  Scenario mixed = with_points({{v.front_overhang + 2.0, 0.0}});
  mixed.obstacles.push_back({{{-3.0, 0.5 * v.width + 0.7}, {3.0, 0.5 * v.width + 0.7}}});
  CHECK(footprint_clearance(mixed, v, origin) == Approx(0.7));
  // A segment through the car, a point inside it, a single-node polyline on its edge: 0.
  Scenario through;
  through.obstacles.push_back({{{1.0, -5.0}, {1.0, 5.0}}});
  CHECK(footprint_clearance(through, v, origin) == 0.0);
  CHECK(footprint_clearance(with_points({{1.0, 0.2}}), v, origin) == 0.0);
  Scenario on_edge;
  on_edge.obstacles.push_back({{{1.0, 0.5 * v.width}}});
  CHECK(footprint_clearance(on_edge, v, origin) == Approx(0.0).margin(1e-12));
  // Nothing there, a cap, a pose that is not finite.
  CHECK(footprint_clearance(Scenario{}, v, origin) == std::numeric_limits<double>::infinity());
  CHECK(footprint_clearance(with_points({{v.front_overhang + 0.5, 0.0}}), v, origin, 0.2) == 0.2);
  CHECK(footprint_clearance(with_points({{v.front_overhang + 0.5, 0.0}}), v, origin, 0.7) ==
        Approx(0.5));
  CHECK(footprint_clearance(with_points({{9.0, 9.0}}), v,
                            {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}) == 0.0);
}

TEST_CASE("footprint clearance agrees with the checker's grown footprint", "[clearance]") {
  // The checker grows the footprint with mitred corners, which reach margin_reach() times farther
  // than the margin: at a margin just above the clearance it must collide, at one that far
  // below it it must not.
  const VehicleParams v;
  CHECK(margin_reach(v) == Approx(1.0 / std::cos(0.5 * (kPi / 2.0 - std::atan2(0.2, 0.3)))));
  VehicleParams box = v;
  box.crop_l = box.crop_w = 0.0;
  CHECK(margin_reach(box) == Approx(std::sqrt(2.0)));
  Rng rng(20261221);
  int checked = 0;
  for (const auto& file : test::json_files(test::bundled_dir())) {
    const Scenario scene = load_scenario(file);
    for (int k = 0; k < 60; ++k) {
      const Pose pose{rng.uniform(-15.0, 15.0) + scene.target.x,
                      rng.uniform(-15.0, 15.0) + scene.target.y, rng.uniform(-kPi, kPi)};
      const double d = footprint_clearance(scene, v, pose);
      if (!(d > 1e-3 && d < 1.0)) continue;
      INFO(file.filename().string() << " pose " << pose.x << ", " << pose.y << ", "
                                    << pose.heading_rad << ": clearance " << d);
      CollisionConfig above, below;
      above.safety_margin_m = d + 1e-6;
      below.safety_margin_m = d / (margin_reach(v) * (1.0 + 1e-9));
      CHECK(CollisionChecker(scene, v, above).collides(pose));
      CHECK_FALSE(CollisionChecker(scene, v, below).collides(pose));
      ++checked;
    }
  }
  CHECK(checked >= 30);
}
