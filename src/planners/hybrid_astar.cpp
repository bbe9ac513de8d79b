// Hybrid A*, structured as PythonRobotics' hybrid_a_star.py: the plan's set-up (the obstacles,
// the grid, the search directions) here, one search in hybrid_astar_search.cpp.
#include "parkbench/planners/hybrid_astar.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "parkbench/core/clearance.hpp"
#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/planners/detail/deadline.hpp"
#include "parkbench/planners/detail/hybrid_astar_search.hpp"
#include "parkbench/planners/holonomic_heuristic.hpp"

namespace parkbench {
namespace detail {

std::vector<double> steering_values(const HybridAStarConfig& config) {
  const double max = config.vehicle.max_steer_rad;
  std::vector<double> values;
  const int n = config.n_steer;
  for (int i = 0; i < n; ++i)
    values.push_back(n == 1 ? -max : -max + 2.0 * max * static_cast<double>(i) / (n - 1));
  values.push_back(0.0);  // np.concatenate((np.linspace(...), [0.0]))
  return values;
}

double rs_path_cost(const rs::Path& path, const HybridAStarConfig& config) {
  const double max_steer = config.vehicle.max_steer_rad;
  double cost = 0.0;
  for (int i = 0; i < path.count; ++i) {
    const rs::Segment& s = path.segments[static_cast<std::size_t>(i)];
    cost += s.length >= 0.0 ? s.length : -s.length * config.back_cost;
    if (i + 1 < path.count &&
        s.length * path.segments[static_cast<std::size_t>(i) + 1].length < 0.0)
      cost += config.switch_back_cost;
    if (s.type != rs::SegmentType::Straight) cost += config.steer_cost * std::abs(max_steer);
  }
  auto steer_of = [&](rs::SegmentType type) {
    return type == rs::SegmentType::Left ? max_steer
                                         : (type == rs::SegmentType::Right ? -max_steer : 0.0);
  };
  for (int i = 0; i + 1 < path.count; ++i)
    cost += config.steer_change_cost *
            std::abs(steer_of(path.segments[static_cast<std::size_t>(i) + 1].type) -
                     steer_of(path.segments[static_cast<std::size_t>(i)].type));
  return cost;
}

}  // namespace detail

namespace {

using Clock = std::chrono::steady_clock;

void sample_polyline(const Polyline& line, double step, std::vector<Point2>& out) {
  if (line.nodes.empty()) return;
  out.push_back(line.nodes.front());
  for (std::size_t i = 0; i + 1 < line.nodes.size(); ++i) {
    const Point2& a = line.nodes[i];
    const Point2& b = line.nodes[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / step)));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  }
}

//! True when filter_obstacles kept every obstacle unchanged, so the search's checker is the
//! evaluation's.
bool same_obstacles(const Scenario& a, const Scenario& b) {
  if (a.obstacle_points.size() != b.obstacle_points.size() ||
      a.obstacles.size() != b.obstacles.size())
    return false;
  auto same = [](const Point2& p, const Point2& q) { return p.x == q.x && p.y == q.y; };
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const std::vector<Point2>& na = a.obstacles[i].nodes;
    const std::vector<Point2>& nb = b.obstacles[i].nodes;
    if (na.size() != nb.size() || !std::equal(na.begin(), na.end(), nb.begin(), same)) return false;
  }
  return true;
}
//! The grid of the search (Config in the original): it covers the obstacles and, here, also
//! start and goal, with grid_margin_cells around.
GridBox search_box(const std::vector<Point2>& points, const Pose& start, const Pose& goal,
                   const HybridAStarConfig& c) {
  GridBox box = GridBox::around(points, {{start.x, start.y}, {goal.x, goal.y}}, c.xy_resolution_m);
  box.min_x -= c.grid_margin_cells;
  box.min_y -= c.grid_margin_cells;
  box.max_x += c.grid_margin_cells;
  box.max_y += c.grid_margin_cells;
  return box;
}

// The goal and clearance of the search with headroom (HybridHeadroomConfig): the target where
// it leaves the room, else the nearest pose within the shift and turn that does, else the one
// with the most room; then the largest of the clearance, its half and its quarter that both
// ends leave. A margin grows the footprint with mitred corners, farther than the margin
// (margin_reach): the ends need that much more room.
struct HeadroomGoal {
  Pose goal;
  double clearance_m{0.0};
};

HeadroomGoal headroom_goal(const Scenario& scenario, const HybridAStarConfig& c) {
  const double reach = margin_reach(c.vehicle);
  const HybridHeadroomConfig& h = c.headroom;
  const double base = c.collision.safety_margin_m;
  const double needed = reach * (base + h.clearance_m);
  auto room = [&](const Pose& p) { return footprint_clearance(scenario, c.vehicle, p, needed); };
  Pose goal = scenario.target;
  double goal_room = room(goal);
  if (goal_room < needed && (h.goal_shift_m > 0.0 || h.goal_turn_rad > 0.0)) {
    // Candidates on a grid a fifth of the shift apart, nearest first (shift and turn each
    // counted as a share of its limit).
    struct Candidate {
      double along, across, turn, distance;
    };
    std::vector<Candidate> candidates;
    const double step = h.goal_shift_m / 5.0;
    for (int i = -5; i <= 5; ++i)
      for (int j = -5; j <= 5; ++j)
        for (int k = -1; k <= 1; ++k) {
          const double a = i * step, b = j * step, t = k * h.goal_turn_rad;
          if ((i == 0 && j == 0 && k == 0) || (h.goal_shift_m == 0.0 && (i || j)) ||
              (h.goal_turn_rad == 0.0 && k) || std::hypot(i, j) > 5.0)
            continue;
          const double d = std::hypot(i, j) / 5.0 + std::abs(k);
          candidates.push_back({a, b, t, d});
        }
    std::stable_sort(
        candidates.begin(), candidates.end(),
        [](const Candidate& x, const Candidate& y) { return x.distance < y.distance; });
    const Pose& t = scenario.target;
    const double cs = std::cos(t.heading_rad), sn = std::sin(t.heading_rad);
    for (const Candidate& k : candidates) {
      const Pose p{t.x + cs * k.along - sn * k.across, t.y + sn * k.along + cs * k.across,
                   normalize_angle(t.heading_rad + k.turn)};
      const double r = room(p);
      if (r > goal_room) {
        goal = p;
        goal_room = r;
      }
      if (goal_room >= needed) break;
    }
  }
  const double ends = std::min(goal_room, room(scenario.start));
  for (const double share : {1.0, 0.5, 0.25})
    if (reach * (base + share * h.clearance_m) <= ends) return {goal, share * h.clearance_m};
  return {goal, 0.0};
}

}  // namespace

HybridAStar::HybridAStar(const HybridAStarConfig& config) : config_(config) { config_.validate(); }

PlanResult HybridAStar::plan(const Scenario& scenario, const PlanOptions& options) {
  const Clock::time_point t0 = Clock::now();
  stats_ = {};
  if (const std::string why = invalid_plan_input(scenario, options); !why.empty())
    return plan_failure(PlanStatus::InvalidInput, why, t0);
  if (!config_.headroom.enabled()) return search(scenario, scenario.target, options, config_, t0);
  const HeadroomGoal aim = headroom_goal(scenario, config_);
  stats_.headroom_clearance_m = aim.clearance_m;
  stats_.headroom_goal_shift_m =
      std::hypot(aim.goal.x - scenario.target.x, aim.goal.y - scenario.target.y);
  HybridAStarConfig tight = config_;
  tight.vehicle.max_steer_rad -= config_.headroom.steer_rad;
  tight.collision.safety_margin_m += aim.clearance_m;
  PlanOptions first = options;
  first.time_budget_s = config_.headroom.share * options.time_budget_s;
  PlanResult with_headroom = search(scenario, aim.goal, first, tight, t0);
  if (with_headroom.status == PlanStatus::Success) {
    with_headroom.message = "with headroom: " + with_headroom.message;
    return with_headroom;
  }
  stats_.without_headroom = true;
  std::vector<Point2> expanded = std::move(with_headroom.expanded);
  PlanResult found = search(scenario, scenario.target, options, config_, t0);
  found.message = "with headroom: " + with_headroom.message + "; without: " + found.message;
  expanded.insert(expanded.end(), found.expanded.begin(), found.expanded.end());
  found.expanded = std::move(expanded);
  return found;
}

PlanResult HybridAStar::search(const Scenario& scenario, const Pose& target,
                               const PlanOptions& options, const HybridAStarConfig& c,
                               Clock::time_point t0) {
  const auto deadline = detail::deadline_after<Clock>(t0, options.time_budget_s);
  const Pose start{scenario.start.x, scenario.start.y, normalize_angle(scenario.start.heading_rad)};
  const Pose goal{target.x, target.y, normalize_angle(target.heading_rad)};

  // Appendix E: only obstacles within obstacle_radius_m of the start take part in the search.
  // The evaluation judges a path against every obstacle, so when the filter dropped any, a second
  // checker over all of them validates the path before it is returned: TPCAP case 19's goal lies
  // 38.5 m from its start, and the paper's 25 m radius dropped the obstacles around the goal.
  const Scenario world = filter_obstacles(scenario, {start.x, start.y}, c.obstacle_radius_m);
  const CollisionChecker checker(world.obstacles, world.obstacle_points, c.vehicle, c.collision);
  std::optional<CollisionChecker> all_obstacles;
  if (!same_obstacles(world, scenario))
    all_obstacles.emplace(scenario.obstacles, scenario.obstacle_points, c.vehicle, c.collision);
  const CollisionChecker& judge = all_obstacles ? *all_obstacles : checker;
  if (judge.collides(start))
    return plan_failure(PlanStatus::StartInCollision, "the start pose collides with an obstacle",
                        t0);
  if (judge.collides(goal))
    return plan_failure(PlanStatus::NoPath, "the target pose collides with an obstacle", t0);

  std::vector<Point2> points = world.obstacle_points;
  for (const Polyline& line : world.obstacles) sample_polyline(line, c.path_step_m, points);
  stats_.obstacle_points = points.size();
  const GridBox box = search_box(points, start, goal, c);
  const detail::HybridSearchSetup setup{c,     checker, judge, box,      points,
                                        start, goal,    t0,    deadline, options.time_budget_s};
  std::vector<Point2> expanded;  // every search's expanded nodes, for pictures (PlanResult)
  PlanResult found = detail::hybrid_astar_search(setup, c.search_from_goal, stats_, expanded);
  // From the goal, a target with no room for one whole motion primitive (a parallel slot that fits
  // the car by centimetres) ends the search at once, while a shot from the start side can still
  // end there exactly: the start side is then searched in the remaining time.
  if (c.search_from_goal && found.status == PlanStatus::NoPath && Clock::now() < deadline) {
    const std::string from_goal = found.message;
    found = detail::hybrid_astar_search(setup, false, stats_, expanded);
    found.message = "from the goal: " + from_goal + "; from the start: " + found.message;
    found.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  found.expanded = std::move(expanded);
  return found;
}

}  // namespace parkbench
