// The smoother on known curves: a circle stays a circle, a straight line stays straight, a
// curvature step becomes a ramp that ends at the planner's pose; collision repair, the margin and
// the plan's own clearance.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/collision.hpp"
#include "parkbench/trajectory/smoother.hpp"
#include "trajectory_test_paths.hpp"

using namespace parkbench;
using parkbench::trajectory::SegmentOutcome;
using parkbench::trajectory::SmootherConfig;

namespace {
double smoother_test_distance(const Pose& a, const Pose& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
}  // namespace

TEST_CASE("smoother: a circle stays a circle", "[trajectory][smoother]") {
  const double radius = 6.0;  // below the ParkBench car's turning limit (4.8 m)
  for (const int gear : {1, -1}) {
    std::vector<PathPoint> arc;
    test::drive_exact(arc, 1.0 / radius, 7.0, gear, {1.0, 2.0, 0.4});
    const Pose c0 = arc.front().pose;
    // The centre lies 1/curvature to the left of the rear axle, whatever the gear.
    const Point2 centre{c0.x - radius * std::sin(c0.heading_rad),
                        c0.y + radius * std::cos(c0.heading_rad)};
    const auto s = trajectory::detail::smooth_segment(arc, 2.0, 0.05, VehicleParams{});
    REQUIRE(s.points.size() == 141);  // 7 m at 0.05 m
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const Pose& p = s.points[i].pose;
      CHECK(std::hypot(p.x - centre.x, p.y - centre.y) == Approx(radius).margin(1e-9));
      CHECK(s.curvature[i] == Approx(1.0 / radius).margin(1e-9));
      CHECK(s.points[i].direction == gear);
    }
    CHECK(s.length_m() == Approx(7.0).margin(1e-9));
    CHECK(smoother_test_distance(s.points.back().pose, arc.back().pose) < 1e-12);
    CHECK(s.max_deviation_m < 1e-3);  // the input's chords sit inside the arc by < 0.1^2 / 8R
  }
}

TEST_CASE("smoother: a straight line stays straight", "[trajectory][smoother]") {
  std::vector<PathPoint> line;
  test::drive_exact(line, 0.0, 5.0, -1, {3.0, -1.0, 2.5});
  const auto s = trajectory::detail::smooth_segment(line, 2.0, 0.05, VehicleParams{});
  REQUIRE(s.points.size() == 101);
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Pose& p = s.points[i].pose;
    // Signed distance from the line through the start along its heading.
    const double off = -(p.x - 3.0) * std::sin(2.5) + (p.y + 1.0) * std::cos(2.5);
    CHECK(std::abs(off) < 1e-12);
    CHECK(p.heading_rad == Approx(2.5).margin(1e-12));
    CHECK(s.curvature[i] == Approx(0.0).margin(1e-12));
    CHECK(s.s_m[i] == Approx(0.05 * static_cast<double>(i)).margin(1e-12));
  }
}

TEST_CASE("smoother: a curvature step becomes a continuous ramp ending at the planner's pose",
          "[trajectory][smoother]") {
  const double kappa = 0.15, window = 2.0, step = 0.05;
  std::vector<PathPoint> path;
  test::drive_exact(path, 0.0, 4.0, 1);
  test::drive_exact(path, kappa, 4.0, 1);
  const auto raw = trajectory::detail::keep_segment(path, VehicleParams{});
  const auto s = trajectory::detail::smooth_segment(path, window, step, VehicleParams{});
  REQUIRE_FALSE(s.points.empty());
  CHECK(smoother_test_distance(s.points.front().pose, path.front().pose) == 0.0);
  CHECK(smoother_test_distance(s.points.back().pose, path.back().pose) < 1e-7);
  CHECK(std::abs(angle_diff(s.points.back().pose.heading_rad, path.back().pose.heading_rad)) <
        1e-7);
  // The planner's curvature jumps by kappa in one step; the box filter spreads it over the
  // window (slope kappa / window), the shooting's bumps add a little.
  double raw_jump = 0.0, jump = 0.0;
  for (std::size_t i = 1; i < raw.curvature.size(); ++i)
    raw_jump = std::max(raw_jump, std::abs(raw.curvature[i] - raw.curvature[i - 1]));
  for (std::size_t i = 1; i < s.curvature.size(); ++i)
    jump = std::max(jump, std::abs(s.curvature[i] - s.curvature[i - 1]));
  CHECK(raw_jump == Approx(kappa).margin(1e-9));
  CHECK(jump == Approx(kappa * step / window).epsilon(0.1));
  // Mid-ramp, at the step itself, the curvature is half of it; far from it, as planned.
  CHECK(s.curvature[80] == Approx(0.5 * kappa).margin(0.01));
  CHECK(s.curvature[20] == Approx(0.0).margin(0.01));
  CHECK(s.curvature[140] == Approx(kappa).margin(0.01));
  // A window of w cuts the corner by about kappa w^2 / 24 (here 0.025 m), spread by the shooting.
  CHECK(s.max_deviation_m < 0.05);
  CHECK(s.max_deviation_m > 0.001);
}

TEST_CASE("smoother: a full-lock S-bend is cut where the car can steer in place",
          "[trajectory][smoother]") {
  // Full right then full left, as Hybrid A* drives: no curvature-continuous curve within the
  // limit joins its ends closely, so it becomes two smoothed arcs with a stop between them.
  const double full = std::tan(VehicleParams{}.max_steer_rad) / VehicleParams{}.wheelbase;
  std::vector<PathPoint> path;
  test::drive_exact(path, -full, 2.8, 1);
  test::drive_exact(path, full, 6.0, 1);
  const auto smoothed = trajectory::smooth_path(path, Scenario{}, VehicleParams{});
  REQUIRE(smoothed.segments.size() == 2);
  CHECK_FALSE(smoothed.segments[0].steer_stop);
  CHECK(smoothed.segments[1].steer_stop);
  CHECK(smoothed.segments[0].outcome == SegmentOutcome::Smoothed);
  CHECK(smoothed.segments[1].outcome == SegmentOutcome::Smoothed);
  CHECK(smoothed.segments[0].length_m() == Approx(2.8).margin(1e-6));
  CHECK(smoothed.segments[1].curvature.front() == Approx(full).margin(1e-9));
  CHECK(smoother_test_distance(smoothed.segments[1].points.back().pose, path.back().pose) < 1e-7);
}

TEST_CASE("smoother: gear segments are cut at every cusp", "[trajectory][smoother]") {
  std::vector<PathPoint> path;
  test::drive_exact(path, 0.1, 2.0, 1);
  path.push_back(path.back());  // a repeated pose is dropped
  test::drive_exact(path, -0.1, 1.5, -1);
  path[5].direction = 0;  // continues the direction before it
  const auto segments = trajectory::split_gear_segments(path);
  REQUIRE(segments.size() == 2);
  CHECK(segments[0].size() == 21);
  CHECK(segments[1].size() == 16);
  CHECK(smoother_test_distance(segments[0].back().pose, segments[1].front().pose) == 0.0);
  CHECK(segments[0][5].direction == 1);
  CHECK(segments[1].front().direction == -1);
  CHECK(trajectory::split_gear_segments({path.front()}).empty());
}

namespace {
//! Does any pose of `points` come within `clearance` of the obstacles of `scene`?
bool comes_within(const std::vector<PathPoint>& points, const Scenario& scene, double clearance) {
  CollisionConfig grown;
  grown.safety_margin_m = clearance;
  const CollisionChecker checker(scene, VehicleParams{}, grown);
  for (const PathPoint& p : points)
    if (checker.collides(p.pose)) return true;
  return false;
}
SmootherConfig config_without_keep() {
  SmootherConfig c;
  c.keep_clearance_m = 0.0;
  return c;
}
}  // namespace

TEST_CASE("smoother: a corner cut does not eat the plan's own clearance",
          "[trajectory][smoother]") {
  // Straight, a left turn at 0.2 /m, straight: the full window cuts the corner by 3.5 cm.
  std::vector<PathPoint> path;
  test::drive_exact(path, 0.0, 4.0, 1);
  test::drive_exact(path, 0.2, 3.0, 1);
  test::drive_exact(path, 0.0, 4.0, 1);
  // A post inside the turn that the plan passes 3.77 cm clear; the full-window smoothing passes
  // it 3 mm clear (found by a scan over posts around the path).
  Scenario scene;
  scene.obstacles = {Polyline{{{5.75, 1.45}, {5.76, 1.45}}}};
  REQUIRE_FALSE(comes_within(path, scene, 0.035));
  SmootherConfig config = config_without_keep();  // only the margin, 0: the corner cut is accepted
  auto smoothed = trajectory::smooth_path(path, scene, VehicleParams{}, config);
  REQUIRE(smoothed.segments.size() == 1);
  CHECK(smoothed.segments[0].outcome == SegmentOutcome::Smoothed);
  CHECK(comes_within(smoothed.path(), scene, 0.005));
  // Keeping 1 cm of the plan's clearance: a smaller window, which hugs the plan.
  config.keep_clearance_m = 0.01;
  smoothed = trajectory::smooth_path(path, scene, VehicleParams{}, config);
  REQUIRE(smoothed.segments.size() == 1);
  CHECK(smoothed.segments[0].outcome == SegmentOutcome::Repaired);
  CHECK_FALSE(comes_within(smoothed.path(), scene, 0.01));
  // 4 cm is more than the plan keeps: the largest of 4, 2 and 1 cm that it keeps, 2 cm, is kept.
  config.keep_clearance_m = 0.04;
  smoothed = trajectory::smooth_path(path, scene, VehicleParams{}, config);
  CHECK_FALSE(comes_within(smoothed.path(), scene, 0.02));
  // A plan 1.8 mm clear keeps less than a quarter of 1 cm: only the margin is asked for, and the
  // smoothing is the one without keep_clearance_m.
  scene.obstacles = {Polyline{{{5.75, 1.41}, {5.76, 1.41}}}};
  REQUIRE(comes_within(path, scene, 0.0025));
  REQUIRE_FALSE(comes_within(path, scene, 0.0));
  const auto plain = trajectory::smooth_path(path, scene, VehicleParams{}, config_without_keep());
  smoothed = trajectory::smooth_path(path, scene, VehicleParams{}, SmootherConfig{});
  REQUIRE(smoothed.path().size() == plain.path().size());
  for (std::size_t i = 0; i < plain.path().size(); ++i)
    CHECK(smoother_test_distance(smoothed.path()[i].pose, plain.path()[i].pose) == 0.0);
  CHECK_FALSE(comes_within(smoothed.path(), scene, 0.0));
}

TEST_CASE("smoother: the margin is kept, and where it cannot be the plan is kept and reported",
          "[trajectory][smoother]") {
  std::vector<PathPoint> path;
  test::drive_exact(path, 0.0, 6.0, 1);
  Scenario scene;
  // A wall 0.3 m beside the car's left side (half width 1 m) along the whole drive.
  scene.obstacles = {Polyline{{{-3.0, 1.3}, {12.0, 1.3}}}};
  SmootherConfig config;
  auto smoothed = trajectory::smooth_path(path, scene, VehicleParams{}, config);
  REQUIRE(smoothed.segments.size() == 1);
  CHECK(smoothed.segments[0].outcome == SegmentOutcome::Smoothed);
  CHECK_FALSE(smoothed.segments[0].collides);
  config.margin_m = 0.25;  // still clear
  smoothed = trajectory::smooth_path(path, scene, VehicleParams{}, config);
  CHECK(smoothed.segments[0].outcome == SegmentOutcome::Smoothed);
  config.margin_m = 0.5;  // more than the 0.3 m there is: no window is clear
  smoothed = trajectory::smooth_path(path, scene, VehicleParams{}, config);
  REQUIRE(smoothed.segments.size() == 1);
  CHECK(smoothed.segments[0].outcome == SegmentOutcome::Kept);
  CHECK(smoothed.segments[0].collides);
  CHECK(smoothed.kept() == 1);
  CHECK(smoothed.path().size() == path.size());
  // Kept pieces are cut where the steering jumps, even by less than 0.05 rad when it does so
  // over a short distance (here 0.04 rad in 0.01 m), so that the car stops to steer rather than
  // crawl through the whole piece.
  std::vector<PathPoint> kink;
  test::drive_exact(kink, 0.0, 3.0, 1);
  test::drive_exact(kink, std::tan(0.04) / VehicleParams{}.wheelbase, 0.01, 1, {}, 0.01);
  test::drive_exact(kink, 0.0, 3.0, 1);
  smoothed = trajectory::smooth_path(kink, scene, VehicleParams{}, config);
  // The jump into the 0.01 m arc is a cut; the one out of it, 0.04 rad over the next 0.1 m, is not.
  REQUIRE(smoothed.segments.size() == 2);
  CHECK(smoothed.segments[0].length_m() == Approx(3.0).margin(1e-9));
  CHECK(smoothed.segments[1].steer_stop);
  CHECK(smoothed.segments[1].points.front().steer_rad == Approx(0.04).margin(1e-6));
  CHECK(smoothed.kept() == 2);
  // A segment below min_segment_m is not smoothed at all.
  std::vector<PathPoint> stub;
  test::drive_exact(stub, 0.0, 0.1, 1);
  const auto short_one = trajectory::smooth_path(stub, Scenario{}, VehicleParams{}, {});
  REQUIRE(short_one.segments.size() == 1);
  CHECK(short_one.segments[0].outcome == SegmentOutcome::Short);
}

TEST_CASE("smoother: a plan that ends within the tolerance is driven onto the target",
          "[trajectory][smoother]") {
  std::vector<PathPoint> path;
  test::drive_exact(path, 0.0, 6.0, 1);  // ends at (6, 0, 0)
  Scenario scene;
  scene.target = {6.1, 0.03, deg_to_rad(1.0)};  // 0.1 m on, 3 cm aside, 1 deg turned
  SmootherConfig config;
  auto smoothed = trajectory::smooth_path(path, scene, VehicleParams{}, config);
  CHECK(smoothed.on_target);
  REQUIRE(smoothed.segments.size() == 1);
  CHECK(smoothed.segments[0].outcome == SegmentOutcome::Smoothed);
  const Pose end = smoothed.path().back().pose;
  CHECK(smoother_test_distance(end, scene.target) < 1e-6);
  CHECK(std::abs(angle_diff(end.heading_rad, scene.target.heading_rad)) < 1e-6);
  CHECK(smoother_test_distance(smoothed.path().front().pose, path.front().pose) < 1e-12);
  // Not asked to: it ends where the plan does.
  SmootherConfig plain = config;
  plain.target_aim_m = plain.target_aim_rad = 0.0;
  smoothed = trajectory::smooth_path(path, scene, VehicleParams{}, plain);
  CHECK_FALSE(smoothed.on_target);
  CHECK(smoother_test_distance(smoothed.path().back().pose, path.back().pose) < 1e-6);
  // Beyond the tolerance (0.3 m off): the plan's end.
  Scenario far = scene;
  far.target.x = 6.3;
  smoothed = trajectory::smooth_path(path, far, VehicleParams{}, config);
  CHECK_FALSE(smoothed.on_target);
  CHECK(smoother_test_distance(smoothed.path().back().pose, path.back().pose) < 1e-6);
  // A wall 6 cm beside the plan's end: the target, which turns the car towards it, would take
  // the plan's 1 cm of kept clearance, so the drive ends where the plan does.
  Scenario walled = scene;
  walled.obstacles = {Polyline{{{4.0, 1.06}, {12.0, 1.06}}}};
  smoothed = trajectory::smooth_path(path, walled, VehicleParams{}, config);
  CHECK_FALSE(smoothed.on_target);
  REQUIRE(smoothed.segments.size() == 1);
  CHECK_FALSE(smoothed.segments[0].collides);
  CHECK(smoother_test_distance(smoothed.path().back().pose, path.back().pose) < 1e-6);
}

TEST_CASE("smoother: configs are validated with the field and value named",
          "[trajectory][smoother]") {
  SmootherConfig c;
  c.window_m = -1.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("SmootherConfig.window_m = -1"));
  c = {};
  c.min_window_m = 3.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("SmootherConfig.min_window_m = 3"));
  c = {};
  c.step_m = 0.5;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("SmootherConfig.step_m = 0.5"));
  c = {};
  c.margin_m = 6.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("SmootherConfig.margin_m = 6"));
  c = {};
  c.keep_clearance_m = -0.01;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("SmootherConfig.keep_clearance_m = -0.01"));
  c = {};
  c.target_aim_m = 2.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("SmootherConfig.target_aim_m = 2"));
  c = {};
  c.target_aim_rad = std::nan("");
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("SmootherConfig.target_aim_rad"));
}
