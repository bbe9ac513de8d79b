// Hybrid A* with headroom: the clearance it keeps where the scene leaves room, and where it
// plans without it.
#include <catch2/catch.hpp>
#include <cmath>

#include "hybrid_astar_scenes.hpp"
#include "parkbench/core/collision.hpp"
#include "parkbench/planners/hybrid_astar.hpp"

using namespace parkbench;
using test::tiny::add_wall;
using test::tiny::check_path;
using test::tiny::open_space;

namespace {
//! The largest |steering| along a path [rad].
double largest_steer(const PlanResult& r) {
  double most = 0.0;
  for (const PathPoint& p : r.path) most = std::max(most, std::abs(p.steer_rad));
  return most;
}
//! Does any pose of the path come within `clearance` of the obstacles?
bool comes_within(const PlanResult& r, const Scenario& s, double clearance) {
  CollisionConfig grown;
  grown.safety_margin_m = clearance;
  const CollisionChecker checker(s, VehicleParams{}, grown);
  for (const PathPoint& p : r.path)
    if (checker.collides(p.pose)) return true;
  return false;
}
}  // namespace

TEST_CASE("Hybrid A* with headroom keeps it where it can and plans without it where it cannot",
          "[hybrid_astar][headroom]") {
  const HybridAStarConfig headroom = HybridAStarConfig::preset("headroom");
  CHECK(headroom.headroom.steer_rad == Approx(deg_to_rad(2.0)));
  CHECK(headroom.headroom.clearance_m == 0.05);
  CHECK(headroom.headroom.share == 0.5);
  CHECK_FALSE(HybridAStarConfig{}.headroom.enabled());
  const double max_steer = VehicleParams{}.max_steer_rad;

  // Into a slot 10 cm wider than the car on each side: the default steers at full lock, and with
  // 2 deg less steering alone the path comes within 5 cm of a wall; with headroom it keeps both.
  Scenario s = open_space({10.0, -5.0, -kPi / 2.0});
  add_wall(s, {8.9, -9.0}, {8.9, -2.5});
  add_wall(s, {11.1, -9.0}, {11.1, -2.5});
  HybridAStarConfig config;
  config.grid_margin_cells = 16;
  const PlanResult plain = HybridAStar(config).plan(s, {});
  check_path(s, plain);
  CHECK(largest_steer(plain) == Approx(max_steer));
  HybridAStarConfig less_steering = config;
  less_steering.vehicle.max_steer_rad -= deg_to_rad(2.0);
  const PlanResult steer_only = HybridAStar(less_steering).plan(s, {});
  check_path(s, steer_only);
  CHECK(comes_within(steer_only, s, 0.05));
  config.headroom = headroom.headroom;
  HybridAStar with(config);
  const PlanResult kept = with.plan(s, {});
  INFO(kept.message);
  check_path(s, kept);
  CHECK(largest_steer(kept) <= max_steer - deg_to_rad(2.0) + 1e-9);
  CHECK_FALSE(comes_within(kept, s, 0.05));
  CHECK_FALSE(with.last_stats().without_headroom);
  CHECK_THAT(kept.message, Catch::StartsWith("with headroom: "));

  // A wall 3 cm beside the target: no drive into it keeps 5 cm, so the search aims at the
  // nearest pose within 0.1 m and 1.5 deg that has the room, and keeps 5 cm all the way.
  Scenario tight = open_space({10.0, 0.0, 0.0});
  add_wall(tight, {8.0, 1.03}, {15.0, 1.03});
  HybridAStar aiming(headroom);
  const PlanResult moved = aiming.plan(tight, {});
  INFO(moved.message);
  REQUIRE(moved.status == PlanStatus::Success);
  const Pose end = moved.path.back().pose;
  Scenario ends_there = tight;
  ends_there.target = end;
  check_path(ends_there, moved);
  const double shift = std::hypot(end.x - tight.target.x, end.y - tight.target.y);
  CHECK(shift > 0.0);
  CHECK(shift <= 0.1 + 1e-9);
  CHECK(std::abs(angle_diff(end.heading_rad, tight.target.heading_rad)) <= deg_to_rad(1.5) + 1e-9);
  CHECK(aiming.last_stats().headroom_goal_shift_m == Approx(shift));
  CHECK(aiming.last_stats().headroom_clearance_m == 0.05);
  CHECK_FALSE(aiming.last_stats().without_headroom);
  CHECK_FALSE(comes_within(moved, tight, 0.05));

  // Held to the target, it asks for the largest of 5, 2.5 and 1.25 cm that the target leaves.
  HybridAStarConfig held = headroom;
  held.headroom.goal_shift_m = 0.0;
  held.headroom.goal_turn_rad = 0.0;
  HybridAStar graded(held);
  const PlanResult kept_to_target = graded.plan(tight, {});
  INFO(kept_to_target.message);
  check_path(tight, kept_to_target);
  CHECK(graded.last_stats().headroom_clearance_m == 0.025);
  CHECK(graded.last_stats().headroom_goal_shift_m == 0.0);
  CHECK_FALSE(comes_within(kept_to_target, tight, 0.025));
  CHECK(comes_within(kept_to_target, tight, 0.05));

  // Two rooms joined by a passage 2 cm wider than the car on each side: both ends leave 5 cm,
  // the search with it finds no way through, and the default search plans, with the same path
  // as without headroom.
  Scenario passage = open_space({22.0, 0.0, 0.0});
  add_wall(passage, {-8.0, -10.0}, {30.0, -10.0});
  add_wall(passage, {30.0, -10.0}, {30.0, 10.0});
  add_wall(passage, {30.0, 10.0}, {-8.0, 10.0});
  add_wall(passage, {-8.0, 10.0}, {-8.0, -10.0});
  for (const double y : {1.02, -1.02}) {
    add_wall(passage, {8.0, y}, {14.0, y});
    add_wall(passage, {8.0, y}, {8.0, y * 10.0 / 1.02});
    add_wall(passage, {14.0, y}, {14.0, y * 10.0 / 1.02});
  }
  const PlanResult reference = HybridAStar(HybridAStarConfig{}).plan(passage, {});
  check_path(passage, reference);
  HybridAStar fallback(headroom);
  const PlanResult r = fallback.plan(passage, {});
  INFO(r.message);
  check_path(passage, r);
  CHECK(fallback.last_stats().headroom_clearance_m == 0.05);
  CHECK(fallback.last_stats().without_headroom);
  CHECK_THAT(r.message, Catch::StartsWith("with headroom: ") && Catch::Contains("; without: "));
  REQUIRE(r.path.size() == reference.path.size());
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    CHECK(r.path[i].pose.x == reference.path[i].pose.x);
    CHECK(r.path[i].pose.y == reference.path[i].pose.y);
  }

  // Bad headroom is named.
  HybridAStarConfig bad;
  bad.headroom.steer_rad = max_steer;
  REQUIRE_THROWS_WITH(bad.validate(), Catch::Contains("headroom.steer_rad"));
  bad = {};
  bad.headroom.share = 0.0;
  REQUIRE_THROWS_WITH(bad.validate(), Catch::Contains("headroom.share = 0"));
  bad = {};
  bad.headroom.clearance_m = -0.01;
  REQUIRE_THROWS_WITH(bad.validate(), Catch::Contains("headroom.clearance_m = -0.01"));
  bad = {};
  bad.headroom.goal_shift_m = std::nan("");
  REQUIRE_THROWS_WITH(bad.validate(), Catch::Contains("headroom.goal_shift_m"));
  bad = {};
  bad.headroom.goal_turn_rad = -0.1;
  REQUIRE_THROWS_WITH(bad.validate(), Catch::Contains("headroom.goal_turn"));
}
