// Closed-loop tracking: the car follows smoothed paths within 0.02 m, forward and in reverse,
// stops at the cusp, never breaks its steering and acceleration limits, and keeps a planner's
// full-lock car-park drive on its path.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/trajectory/tracked_evaluation.hpp"
#include "parkbench/trajectory/tracker.hpp"
#include "trajectory_test_paths.hpp"

using namespace parkbench;
using namespace parkbench::trajectory;

namespace {
//! Straight, a clothoid-smoothed turn, straight again, then back on a turn the other way.
Trajectory tracker_test_trajectory(int first_gear) {
  std::vector<PathPoint> path;
  test::drive_exact(path, 0.0, 3.0, first_gear, {2.0, 1.0, 0.3});
  test::drive_exact(path, 0.18, 4.0, first_gear);
  test::drive_exact(path, 0.0, 2.0, first_gear);
  test::drive_exact(path, -0.12, 5.0, -first_gear);
  return make_trajectory(smooth_path(path, Scenario{}, VehicleParams{}), VehicleParams{});
}

double tracker_test_distance(const Pose& a, const Pose& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
}  // namespace

TEST_CASE("tracker: Stanley follows a smoothed path within 0.02 m in both gears",
          "[trajectory][tracker]") {
  for (const int gear : {1, -1}) {
    INFO("first gear " << gear);
    const Trajectory t = tracker_test_trajectory(gear);
    REQUIRE(t.segments.size() == 2);
    const TrackResult r = track(t, VehicleParams{});
    CHECK(r.settled);
    CHECK(r.max_lateral_error_m <= 0.02);
    CHECK(r.mean_lateral_error_m <= r.max_lateral_error_m);
    const Pose end = t.points.back().pose;
    CHECK(tracker_test_distance(r.driven.back().pose, end) <= 0.02);
    CHECK(std::abs(angle_diff(r.driven.back().pose.heading_rad, end.heading_rad)) <= 0.01);
    CHECK(r.duration_s >= t.duration_s());
    CHECK(r.duration_s <= t.duration_s() + TrackerConfig{}.settle_s);
    CHECK(r.driven.front().direction == gear);
    CHECK(r.driven.back().direction == -gear);
  }
}

TEST_CASE("tracker: pure pursuit is exact on a circle and close on a smoothed path",
          "[trajectory][tracker]") {
  std::vector<PathPoint> arc;
  test::drive_exact(arc, 1.0 / 6.0, 8.0, 1);
  const Trajectory circle =
      make_trajectory(smooth_path(arc, Scenario{}, VehicleParams{}), VehicleParams{});
  TrackerConfig pp;
  pp.kind = TrackerKind::PurePursuit;
  const TrackResult on_circle = track(circle, VehicleParams{}, {}, pp);
  CHECK(on_circle.settled);
  // On the circle the lookahead arc is the circle itself; only past the end, where the lookahead
  // point leaves it along the end's tangent, does the car stray, by millimetres.
  CHECK(on_circle.max_lateral_error_m <= 0.02);
  for (const int gear : {1, -1}) {
    INFO("first gear " << gear);
    const TrackResult smoothed = track(tracker_test_trajectory(gear), VehicleParams{}, {}, pp);
    CHECK(smoothed.settled);
    CHECK(smoothed.max_lateral_error_m <= 0.10);
  }
}

TEST_CASE("tracker: the car keeps its steering, steering-rate and acceleration limits",
          "[trajectory][tracker]") {
  MotionLimits limits;
  limits.max_steer_rate_radps = 0.3;
  limits.max_accel_mps2 = 0.6;
  VehicleParams vehicle;
  std::vector<PathPoint> path;
  test::drive_exact(path, 0.0, 2.0, 1);
  test::drive_exact(path, 0.2, 3.0, 1);
  // The planner's path as it is (kept): a steering jump the car cannot follow at once.
  SmoothedPath kept;
  kept.segments.push_back(trajectory::detail::keep_segment(path, vehicle));
  const Trajectory t = make_trajectory(kept, vehicle, limits);
  const TrackerConfig config;
  const TrackResult r = track(t, vehicle, limits, config);
  double last_speed = 0.0;
  for (std::size_t i = 1; i < r.driven.size(); ++i) {
    CHECK(std::abs(r.driven[i].steer_rad) <= vehicle.max_steer_rad + 1e-12);
    CHECK(std::abs(r.driven[i].steer_rad - r.driven[i - 1].steer_rad) <=
          limits.max_steer_rate_radps * config.dt_s + 1e-12);
    const Pose& a = r.driven[i - 1].pose;
    const Pose& b = r.driven[i].pose;
    const double speed = std::hypot(b.x - a.x, b.y - a.y) / config.dt_s;
    // The step's mean speed moves by at most a dt between steps (mean of two speeds).
    CHECK(std::abs(speed - last_speed) <= limits.max_accel_mps2 * config.dt_s + 1e-6);
    last_speed = speed;
  }
  CHECK(r.settled);
  CHECK(r.max_lateral_error_m <= 0.05);
}

TEST_CASE("tracker: configs are validated with the field and value named",
          "[trajectory][tracker]") {
  TrackerConfig c;
  c.dt_s = 0.5;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("TrackerConfig.dt_s = 0.5"));
  c = {};
  c.stanley_gain = -1.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("TrackerConfig.stanley_gain = -1"));
  CHECK(track(Trajectory{}, VehicleParams{}).driven.empty());
}

TEST_CASE("tracker: a gentle gain keeps Hybrid A*'s full-lock car-park drive on its path",
          "[trajectory][tracker]") {
  // A generated car park of the validation seeds (angled family, real_lot level, seed 1,000,000,
  // scene 23) where Hybrid A* drives long arcs at full lock. There a stiff gain answers a
  // millimetre inside the arc with less steering, overshoots outwards and cannot steer back.
  const Scenario scene = generator::generate_scene(
      generator::default_generator_config(), generator::Family::Angled, "real_lot", 1000000, 23);
  const PlanResult plan = HybridAStar().plan(scene, {});
  REQUIRE(plan.status == PlanStatus::Success);
  const TrackedCase gentle = track_case(scene, plan, score::SuccessCriteria{});
  CHECK(gentle.success());
  CHECK(gentle.max_lateral_error_m < 0.06);
  TrackingOptions stiff_options;
  stiff_options.tracker.stanley_gain = 2.0;  // the gain before: ratchets outwards, touches
  const TrackedCase stiff = track_case(scene, plan, score::SuccessCriteria{}, stiff_options);
  CHECK_FALSE(stiff.success());
  CHECK(stiff.max_lateral_error_m > 0.1);
}
