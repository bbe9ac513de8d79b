// Properties on random Reeds-Shepp paths (the shapes Hybrid A* ends with), seeded from Catch's
// printed seed: every smoothed piece starts and ends where the planner's does, keeps the
// vehicle's curvature limit with a curvature that changes little between neighbouring poses, the
// trajectory keeps every motion limit, and the tracked car stays within 0.05 m of it.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/trajectory/tracker.hpp"

using namespace parkbench;
using namespace parkbench::trajectory;

TEST_CASE("random Reeds-Shepp paths: smoothed, timed and tracked within the limits",
          "[trajectory][property]") {
  Rng rng(Catch::rngSeed());
  const VehicleParams vehicle;
  const double radius = vehicle.min_turning_radius();
  const double kappa_max = 1.0 / radius;
  for (int k = 0; k < 12; ++k) {
    const Pose goal{rng.uniform(-12.0, 12.0), rng.uniform(-8.0, 8.0), rng.uniform(-kPi, kPi)};
    INFO("case " << k << ": goal " << goal.x << ", " << goal.y << ", " << goal.heading_rad);
    const auto rs = rs::shortest_path({}, goal, radius);
    REQUIRE(rs);
    const std::vector<PathPoint> path = rs::interpolate(*rs, {}, radius, 0.1, vehicle.wheelbase);
    const SmoothedPath smoothed = smooth_path(path, Scenario{}, vehicle);
    REQUIRE_FALSE(smoothed.segments.empty());
    const auto& first = smoothed.segments.front().points.front().pose;
    const auto& last = smoothed.segments.back().points.back().pose;
    CHECK(std::hypot(first.x, first.y) < 1e-9);
    CHECK(std::hypot(last.x - goal.x, last.y - goal.y) < 1e-6);
    CHECK(std::abs(angle_diff(last.heading_rad, goal.heading_rad)) < 1e-6);
    for (std::size_t i = 0; i < smoothed.segments.size(); ++i) {
      const SmoothedSegment& s = smoothed.segments[i];
      if (i > 0) {  // consecutive pieces meet
        const Pose& a = smoothed.segments[i - 1].points.back().pose;
        CHECK(std::hypot(s.points.front().pose.x - a.x, s.points.front().pose.y - a.y) < 1e-6);
      }
      CHECK(s.outcome != SegmentOutcome::Kept);  // nothing to collide with
      for (std::size_t j = 0; j < s.curvature.size(); ++j) {
        CHECK(std::abs(s.curvature[j]) <= kappa_max * (1.0 + 1e-9));
        // A smoothed piece's curvature ramps at most 2 kappa_max over the smallest window.
        if (j > 0 && s.outcome != SegmentOutcome::Short)
          CHECK(std::abs(s.curvature[j] - s.curvature[j - 1]) <=
                2.0 * kappa_max * SmootherConfig{}.step_m / SmootherConfig{}.min_window_m + 1e-6);
      }
    }
    const Trajectory t = make_trajectory(smoothed, vehicle);
    CHECK(limit_usage(t).within(MotionLimits{}, vehicle));
    const TrackResult r = track(t, vehicle);
    CHECK(r.settled);
    CHECK(r.max_lateral_error_m <= 0.05);
    CHECK(std::hypot(r.driven.back().pose.x - goal.x, r.driven.back().pose.y - goal.y) <= 0.05);
  }
}
