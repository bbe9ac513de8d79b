// HybridAStarConfig validation and presets, and the obstacle radius filter of appendix E.
#include <cmath>
#include <string>
#include <utility>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/planners/hybrid_astar.hpp"

namespace parkbench {
namespace {

//! The library's field check with this file's owner.
void require(bool ok, const char* field, double value, const std::string& reason) {
  ::parkbench::detail::require(ok, "HybridAStarConfig", field, value, reason);
}
void require_positive(const char* field, double value) {
  require(std::isfinite(value) && value > 0.0, field, value, "must be finite and > 0");
}
void require_non_negative(const char* field, double value) {
  require(std::isfinite(value) && value >= 0.0, field, value, "must be finite and >= 0");
}

}  // namespace

void HybridAStarConfig::validate() const {
  require_positive("xy_resolution_m", xy_resolution_m);
  require(
      std::isfinite(yaw_resolution_rad) && yaw_resolution_rad > 0.0 && yaw_resolution_rad <= kPi,
      "yaw_resolution_rad", yaw_resolution_rad, "must be in (0, pi]");
  require_positive("motion_resolution_m", motion_resolution_m);
  require(n_steer >= 1 && n_steer <= 201, "n_steer", n_steer, "must be in [1, 201]");
  require(std::isfinite(path_step_m) && path_step_m > 0.0 && path_step_m <= 0.1, "path_step_m",
          path_step_m, "must be in (0, 0.1] (paths are sampled at most 0.1 m apart)");
  require_non_negative("switch_back_cost", switch_back_cost);
  require_non_negative("back_cost", back_cost);
  require_non_negative("steer_change_cost", steer_change_cost);
  require_non_negative("steer_cost", steer_cost);
  require_non_negative("heuristic_cost", heuristic_cost);
  require(config::is_named(heuristic, kHybridHeuristicNames), "heuristic",
          static_cast<int>(heuristic),
          "must be one of " + config::names_list(kHybridHeuristicNames));
  require_non_negative("shot_spacing_m", shot_spacing_m);
  require(max_shot_candidates >= 0 && max_shot_candidates <= 1000, "max_shot_candidates",
          max_shot_candidates, "must be in [0, 1000] (0: all)");
  require_positive("obstacle_radius_m", obstacle_radius_m);
  require(std::isfinite(heuristic_robot_radius_m), "heuristic_robot_radius_m",
          heuristic_robot_radius_m, "must be finite (< 0 selects the bubble radius)");
  require(grid_margin_cells >= 0 && grid_margin_cells <= 1000, "grid_margin_cells",
          grid_margin_cells, "must be in [0, 1000]");
  require(max_expansions >= 0, "max_expansions", max_expansions, "must be >= 0 (0: no limit)");
  vehicle.validate();
  collision.validate();
  require(std::isfinite(headroom.steer_rad) && headroom.steer_rad >= 0.0 &&
              headroom.steer_rad < vehicle.max_steer_rad,
          "headroom.steer_rad", headroom.steer_rad, "must be in [0, vehicle.max_steer_rad)");
  require(std::isfinite(headroom.clearance_m) && headroom.clearance_m >= 0.0 &&
              collision.safety_margin_m + headroom.clearance_m <= 5.0,
          "headroom.clearance_m", headroom.clearance_m,
          "must be >= 0 with collision.safety_margin_m + it <= 5");
  require(std::isfinite(headroom.share) && headroom.share > 0.0 && headroom.share <= 1.0,
          "headroom.share", headroom.share, "must be in (0, 1]");
  require(std::isfinite(headroom.goal_shift_m) && headroom.goal_shift_m >= 0.0 &&
              headroom.goal_shift_m <= 1.0,
          "headroom.goal_shift_m", headroom.goal_shift_m, "must be in [0, 1]");
  require(std::isfinite(headroom.goal_turn_rad) && headroom.goal_turn_rad >= 0.0 &&
              headroom.goal_turn_rad <= deg_to_rad(10.0),
          "headroom.goal_turn_rad", headroom.goal_turn_rad, "must be in [0, 10 deg]");
}

double HybridAStarConfig::heuristic_robot_radius() const {
  if (heuristic_robot_radius_m >= 0.0) return heuristic_robot_radius_m;
  // car.py: BUBBLE_R = hypot((LF + LB) / 2, W / 2).
  return std::hypot(0.5 * vehicle.length, 0.5 * vehicle.width);
}

const char* to_string(HybridHeuristic heuristic) {
  return config::name_of(heuristic, kHybridHeuristicNames);
}

HybridHeuristic hybrid_heuristic_from_string(const std::string& name) {
  return config::value_of(name, kHybridHeuristicNames, "HybridAStarConfig: heuristic");
}

std::vector<std::string> HybridAStarConfig::preset_names() {
  return {"default", "paper", "paper_new", "headroom"};
}

HybridAStarConfig HybridAStarConfig::preset(const std::string& name) {
  HybridAStarConfig config;
  if (name == "default" || name.empty()) return config;
  if (name == "headroom") {
    // 30 of the car's 32 deg and 5 cm: chosen on the bundled scenes, where the lateral error
    // fell from 0.041 to 0.002 m (docs/trajectory.md).
    config.headroom.steer_rad = deg_to_rad(2.0);
    config.headroom.clearance_m = 0.05;
    return config;
  }
  if (name == "paper" || name == "paper_new") {
    // Appendix E's best configuration (bold row: xy 0.5 m, yaw 5 deg, motion 1.0 m, 20 steering
    // values, obstacles within 25 m of the start) with PythonRobotics' default cost weights and
    // its holonomic heuristic, a shot at every expansion and no grid margin.
    config.n_steer = 20;
    config.switch_back_cost = 100.0;
    config.back_cost = 5.0;
    config.steer_change_cost = 5.0;
    config.steer_cost = 1.0;
    config.heuristic_cost = 5.0;
    config.back_cost_on_motions = false;
    config.heuristic = HybridHeuristic::Holonomic;
    config.search_from_goal = false;
    config.shot_spacing_m = 0.0;
    config.max_shot_candidates = 0;
    config.obstacle_radius_m = 25.0;
    config.heuristic_robot_radius_m = -1.0;
    config.grid_margin_cells = 0;
  }
  if (name == "paper") return config;
  if (name == "paper_new") {
    // Appendix E, "New values": switch-back 2.0, reverse 1.3, steer 0.2, steer change 0.1,
    // heuristic 1.0; grid and motions as the best configuration.
    config.switch_back_cost = 2.0;
    config.back_cost = 1.3;
    config.steer_cost = 0.2;
    config.steer_change_cost = 0.1;
    config.heuristic_cost = 1.0;
    return config;
  }
  throw Error("HybridAStarConfig: unknown preset '" + name +
              "' (known: default, paper, paper_new, headroom)");
}

namespace {

//! Parameter interval [t0, t1] of a + t (b - a), t in [0, 1], within `radius` of `c`.
bool clip_to_disc(const Point2& a, const Point2& b, const Point2& c, double radius, double& t0,
                  double& t1) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double fx = a.x - c.x, fy = a.y - c.y;
  const double qa = dx * dx + dy * dy;
  const double qb = 2.0 * (fx * dx + fy * dy);
  const double qc = fx * fx + fy * fy - radius * radius;
  if (qa <= 0.0) {  // zero-length segment: a point
    t0 = 0.0;
    t1 = 1.0;
    return qc <= 0.0;
  }
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc < 0.0) return false;
  const double root = std::sqrt(disc);
  t0 = std::max(0.0, (-qb - root) / (2.0 * qa));
  t1 = std::min(1.0, (-qb + root) / (2.0 * qa));
  return t0 <= t1;
}

Point2 lerp(const Point2& a, const Point2& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}

}  // namespace

Scenario filter_obstacles(const Scenario& scenario, const Point2& center, double radius_m) {
  Scenario out;
  out.name = scenario.name;
  out.source_path = scenario.source_path;
  out.start = scenario.start;
  out.target = scenario.target;
  out.dropped_outliers = scenario.dropped_outliers;
  const double r2 = radius_m * radius_m;
  for (const Point2& p : scenario.obstacle_points) {
    const double dx = p.x - center.x, dy = p.y - center.y;
    if (dx * dx + dy * dy <= r2) out.obstacle_points.push_back(p);
  }
  for (const Polyline& line : scenario.obstacles) {
    if (line.nodes.size() == 1) {
      const double dx = line.nodes[0].x - center.x, dy = line.nodes[0].y - center.y;
      if (dx * dx + dy * dy <= r2) out.obstacles.push_back(line);
      continue;
    }
    Polyline current;
    for (std::size_t i = 0; i + 1 < line.nodes.size(); ++i) {
      const Point2& a = line.nodes[i];
      const Point2& b = line.nodes[i + 1];
      double t0 = 0.0, t1 = 0.0;
      if (!clip_to_disc(a, b, center, radius_m, t0, t1)) {
        if (current.nodes.size() >= 2) out.obstacles.push_back(std::move(current));
        current = {};
        continue;
      }
      // A piece that starts inside the segment begins a new polyline.
      if (t0 > 0.0 || current.nodes.empty()) {
        if (current.nodes.size() >= 2) out.obstacles.push_back(std::move(current));
        current = {};
        current.nodes.push_back(lerp(a, b, t0));
      }
      current.nodes.push_back(lerp(a, b, t1));
      if (t1 < 1.0) {
        if (current.nodes.size() >= 2) out.obstacles.push_back(std::move(current));
        current = {};
      }
    }
    if (current.nodes.size() >= 2) out.obstacles.push_back(std::move(current));
  }
  return out;
}

}  // namespace parkbench
