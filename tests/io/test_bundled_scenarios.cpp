// The hand-made scenarios shipped in scenarios/: they load, look like ParkBench scenes, and
// their start and target footprints are free.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/collision_brute_force.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;

TEST_CASE("bundled scenarios load with free start and target", "[scenario_io][bundled]") {
  const auto files = test::json_files(test::bundled_dir());
  REQUIRE(files.size() >= 4);
  const VehicleParams vehicle;
  // The exact check must agree both with the target cleared and with it not cleared: a bundled
  // scene has no obstacle inside the target at all.
  LoaderConfig uncleared;
  uncleared.clear_target_footprint = false;
  for (const auto& file : files) {
    INFO(file);
    const Scenario s = load_scenario(file);
    const Scenario raw = load_scenario(file, uncleared);
    CHECK(s.dropped_outliers == 0);
    CHECK(s.obstacle_points.size() == raw.obstacle_points.size());
    const double d = std::hypot(s.start.x - s.target.x, s.start.y - s.target.y);
    CHECK(d >= 5.0);
    CHECK(d <= 12.5);
    const double turn = std::abs(angle_diff(s.start.heading_rad, s.target.heading_rad));
    CHECK(turn >= deg_to_rad(55.0));
    CHECK(turn <= deg_to_rad(95.0));
    for (const Scenario* scene : {&s, &raw}) {
      const CollisionChecker checker(*scene, vehicle);
      CHECK_FALSE(checker.collides(scene->start));
      CHECK_FALSE(checker.collides(scene->target));
      CHECK_FALSE(checker.collides_brute_force(scene->target));
    }
    // Some clearance at the target, but a tight one (a real slot, not an open field).
    CollisionConfig grown;
    grown.safety_margin_m = 0.15;
    CHECK_FALSE(CollisionChecker(s, vehicle, grown).collides(s.target));
    grown.safety_margin_m = 1.0;
    CHECK(CollisionChecker(s, vehicle, grown).collides(s.target));
  }
}
