#pragma once
// Tiny Hybrid A* scenes built in code, and the checks every successful path must pass.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/collision.hpp"
#include "parkbench/planners/planner.hpp"

namespace parkbench::test::tiny {

inline Scenario open_space(const Pose& target) {
  Scenario s;
  s.name = "open";
  s.start = {0.0, 0.0, 0.0};
  s.target = target;
  return s;
}

inline void add_wall(Scenario& s, Point2 a, Point2 b) {
  s.obstacles.push_back({{a, b}});
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = static_cast<int>(std::ceil(len / 0.1));
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    s.obstacle_points.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
  }
}

//! The common checks on a successful path: starts at the start, sampled <= 0.1 m, every pose free
//! (against the full obstacle set), ends at the target.
inline void check_path(const Scenario& s, const PlanResult& r) {
  REQUIRE(r.status == PlanStatus::Success);
  REQUIRE(r.path.size() >= 2);
  CHECK(r.path.front().pose.x == Approx(s.start.x));
  CHECK(r.path.front().pose.y == Approx(s.start.y));
  const CollisionChecker checker(s, VehicleParams{});
  double max_gap = 0.0;
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    const PathPoint& p = r.path[i];
    REQUIRE(is_finite(p.pose));
    REQUIRE((p.direction == 1 || p.direction == -1));
    REQUIRE_FALSE(checker.collides(p.pose));
    if (i > 0) {
      const Pose& q = r.path[i - 1].pose;
      max_gap = std::max(max_gap, std::hypot(p.pose.x - q.x, p.pose.y - q.y));
    }
  }
  CHECK(max_gap <= 0.1 + 1e-9);
  // Each point's direction is the way the car moved to reach it (searching from the goal flips
  // every motion, so this catches a reversal off by one point).
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const Pose& a = r.path[i - 1].pose;
    const Pose& b = r.path[i].pose;
    const double along =
        (b.x - a.x) * std::cos(a.heading_rad) + (b.y - a.y) * std::sin(a.heading_rad);
    if (std::abs(along) > 1e-6) CHECK(along * r.path[i].direction > 0.0);
  }
  const Pose& end = r.path.back().pose;
  CHECK(std::hypot(end.x - s.target.x, end.y - s.target.y) < 1e-3);
  CHECK(std::abs(angle_diff(end.heading_rad, s.target.heading_rad)) < 1e-3);
}

inline int pivots(const PlanResult& r) {
  int count = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i)
    if (r.path[i].direction != r.path[i - 1].direction) ++count;
  return count;
}

}  // namespace parkbench::test::tiny
