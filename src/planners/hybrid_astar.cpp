// Hybrid A* search, structured as PythonRobotics' hybrid_a_star.py (function names cited below).
#include "parkbench/planners/hybrid_astar.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <optional>
#include <queue>
#include <tuple>
#include <utility>

#include "parkbench/core/bicycle_model.hpp"
#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/planners/detail/deadline.hpp"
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

//! calc_cost's penalty for a node whose 2D cell the heuristic cannot reach.
constexpr double kUnreachablePenalty = 999999999.0;
//! The Reeds-Shepp-grid heuristic's penalty for such a node [m]: large against any parking
//! manoeuvre, small enough that the Reeds-Shepp length still orders those nodes.
constexpr double kUnreachableMetres = 1.0e4;

struct Node {
  Pose pose{};
  double steer_rad{0.0};
  double g{0.0};
  int parent{-1};
  int key{0};
  int direction{1};  //!< +1 forward, -1 reverse; the start counts as forward (as the original)
};

//! Every sample of one constant-steer motion from `from`: n equal steps of the bicycle model.
void simulate_motion(const Pose& from, double steer, int direction, double arc_m, double step_m,
                     const VehicleParams& vehicle, std::vector<Pose>& out) {
  const int n = std::max(1, static_cast<int>(std::ceil(arc_m / step_m - 1e-9)));
  const Control control{direction * arc_m / n, 0.0};
  VehicleState state{from, steer};
  out.clear();
  for (int i = 0; i < n; ++i) {
    state = bicycle_step(state, control, vehicle);
    state.steer_rad = steer;  // bicycle_step clamps; keep the commanded value exactly
    out.push_back(state.pose);
  }
}

//! Does any pose of rs::interpolate(path, start, radius, step_m) collide? The same poses, computed
//! one by one (each closed-form from its segment's start, as rs::interpolate does), every 8th
//! first, so that a blocked candidate, the common case, costs a few poses instead of all of them.
bool rs_collides(const rs::Path& path, const Pose& start, double radius, double step_m,
                 const CollisionChecker& checker) {
  constexpr int kStride = 8;
  std::array<Pose, 5> seg_start{};
  std::array<int, 5> pieces{};
  Pose p = start;
  p.heading_rad = normalize_angle(start.heading_rad);
  for (int i = 0; i < path.count; ++i) {
    const rs::Segment& s = path.segments[static_cast<std::size_t>(i)];
    seg_start[static_cast<std::size_t>(i)] = p;
    pieces[static_cast<std::size_t>(i)] =
        std::max(1, static_cast<int>(std::ceil(std::fabs(s.length) / step_m)));
    p = rs::advance(p, s, radius);
  }
  for (const bool coarse : {true, false}) {
    int index = 0;
    for (int i = 0; i < path.count; ++i) {
      const rs::Segment& s = path.segments[static_cast<std::size_t>(i)];
      const int n = pieces[static_cast<std::size_t>(i)];
      for (int k = 1; k <= n; ++k, ++index) {
        if (((index + 1) % kStride == 0) != coarse) continue;
        const Pose q = rs::advance(seg_start[static_cast<std::size_t>(i)],
                                   {s.type, k == n ? s.length : s.length * k / n}, radius);
        if (checker.collides(q)) return true;
      }
    }
  }
  return false;
}

//! Any pose in collision? Checks every `stride`-th pose first, so that a colliding candidate
//! is usually rejected after a few checks; the answer is the same as checking all in order.
bool any_collision(const std::vector<Pose>& poses, const CollisionChecker& checker) {
  constexpr std::size_t kStride = 8;
  for (std::size_t i = kStride - 1; i < poses.size(); i += kStride)
    if (checker.collides(poses[i])) return true;
  for (std::size_t i = 0; i < poses.size(); ++i)
    if ((i + 1) % kStride != 0 && checker.collides(poses[i])) return true;
  return false;
}

//! Index of the first colliding point, or path.size(): the evaluation's test
//! (score::first_collision; the planners module does not depend on eval).
std::size_t eval_first_collision(const std::vector<PathPoint>& path,
                                 const CollisionChecker& checker) {
  for (std::size_t i = 0; i < path.size(); ++i)
    if (checker.collides(path[i].pose)) return i;
  return path.size();
}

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

bool finite_obstacles(const Scenario& s) {
  for (const Point2& p : s.obstacle_points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  for (const Polyline& line : s.obstacles)
    for (const Point2& p : line.nodes)
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  return true;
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

}  // namespace

HybridAStar::HybridAStar(const HybridAStarConfig& config) : config_(config) { config_.validate(); }

PlanResult HybridAStar::plan(const Scenario& scenario, const PlanOptions& options) {
  const Clock::time_point t0 = Clock::now();
  stats_ = {};
  const HybridAStarConfig& c = config_;
  if (!is_finite(scenario.start) || !is_finite(scenario.target) || !finite_obstacles(scenario))
    return plan_failure(PlanStatus::InvalidInput, "non-finite start, target or obstacle coordinate",
                        t0);
  if (!(std::isfinite(options.time_budget_s) && options.time_budget_s > 0.0))
    return plan_failure(PlanStatus::InvalidInput,
                        "time_budget_s = " + std::to_string(options.time_budget_s) + " must be > 0",
                        t0);
  const auto deadline = detail::deadline_after<Clock>(t0, options.time_budget_s);
  const Pose start{scenario.start.x, scenario.start.y, normalize_angle(scenario.start.heading_rad)};
  const Pose goal{scenario.target.x, scenario.target.y,
                  normalize_angle(scenario.target.heading_rad)};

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

  // The grid covers the obstacles (Config in the original) and, here, also start and goal.
  std::vector<Point2> points = world.obstacle_points;
  for (const Polyline& line : world.obstacles) sample_polyline(line, c.path_step_m, points);
  stats_.obstacle_points = points.size();
  GridBox box = GridBox::around(points, {{start.x, start.y}, {goal.x, goal.y}}, c.xy_resolution_m);
  box.min_x -= c.grid_margin_cells;
  box.min_y -= c.grid_margin_cells;
  box.max_x += c.grid_margin_cells;
  box.max_y += c.grid_margin_cells;
  const bool rs_grid = c.heuristic == HybridHeuristic::ReedsSheppGrid;
  std::vector<Point2> expanded;  // every search's expanded nodes, for pictures (PlanResult)
  auto search = [&](bool reversed) -> PlanResult {
    // Searching from the goal, the tight part (leaving the slot) is searched and the shot goes to
    // the start, in the open aisle, where it rarely hits anything. Motions are reversible, so the
    // path found is driven backwards: its directions flip.
    const Pose root = reversed ? goal : start;
    const Pose aim = reversed ? start : goal;
    const HolonomicHeuristic heuristic(box, points, {aim.x, aim.y}, c.heuristic_robot_radius(),
                                       rs_grid, deadline);
    stats_.heuristic_cells = heuristic.reachable_cells();
    if (heuristic.timed_out())
      return plan_failure(PlanStatus::Timeout,
                          "time budget " + std::to_string(options.time_budget_s) +
                              " s spent building the holonomic heuristic (" +
                              std::to_string(box.width()) + " x " + std::to_string(box.height()) +
                              " cells)",
                          t0);
    const double radius = c.vehicle.min_turning_radius();

    const int min_yaw = static_cast<int>(std::lround(-kPi / c.yaw_resolution_rad)) - 1;
    const int max_yaw = static_cast<int>(std::lround(kPi / c.yaw_resolution_rad));
    const std::size_t xy_cells =
        static_cast<std::size_t>(box.width()) * static_cast<std::size_t>(box.height());
    const std::size_t keys = xy_cells * static_cast<std::size_t>(max_yaw - min_yaw + 1);
    // calc_index: (yaw, y, x) flattened.
    auto key_of = [&](const Pose& p, int& ix, int& iy) {
      ix = box.cell(p.x);
      iy = box.cell(p.y);
      const int iyaw = static_cast<int>(std::lround(p.heading_rad / c.yaw_resolution_rad));
      return static_cast<int>(static_cast<std::size_t>(iyaw - min_yaw) * xy_cells +
                              static_cast<std::size_t>(iy - box.min_y) * box.width() +
                              static_cast<std::size_t>(ix - box.min_x));
    };
    // Grid distance to the goal in metres (the shot schedule's measure); the Reeds-Shepp length
    // where the grid has no value.
    auto grid_m = [&](const Pose& p, int ix, int iy) {
      const double h = heuristic.cost(ix, iy);
      if (std::isfinite(h)) return h * c.xy_resolution_m;
      const auto shortest = rs::shortest_path(p, aim, radius);
      return shortest ? shortest->total_length : kUnreachablePenalty;
    };
    // calc_cost: g + H_COST * h, or a huge penalty where the heuristic has no value. The
    // Reeds-Shepp-grid heuristic is in metres: the larger of the obstacle-free Reeds-Shepp length
    // (it knows the turning radius and the heading) and the grid distance (it knows the obstacles).
    auto f_of = [&](const Node& n, int ix, int iy) {
      const double h = heuristic.cost(ix, iy);
      if (!rs_grid) return n.g + (std::isfinite(h) ? c.heuristic_cost * h : kUnreachablePenalty);
      const auto shortest = rs::shortest_path(n.pose, aim, radius);
      const double rs_m = shortest ? shortest->total_length : 0.0;
      const double estimate =
          std::isfinite(h) ? std::max(rs_m, h * c.xy_resolution_m) : rs_m + kUnreachableMetres;
      return n.g + c.heuristic_cost * estimate;
    };

    std::vector<Node> nodes;
    std::vector<int> best(keys, -1);  // the open node of each cell
    std::vector<unsigned char> closed(keys, 0);
    using Item = std::tuple<double, int, int>;  // (f, key, node): ties by index as heapq's tuples
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;

    {
      Node s;
      s.pose = root;
      // The original counts the start as driving forward; from the goal, no direction is set.
      s.direction = reversed ? 0 : 1;
      int ix = 0, iy = 0;
      s.key = key_of(root, ix, iy);
      nodes.push_back(s);
      best[static_cast<std::size_t>(s.key)] = 0;
      open.push({f_of(s, ix, iy), s.key, 0});
    }

    const std::vector<double> steers = detail::steering_values(c);
    std::vector<rs::Path> candidates;
    std::vector<std::pair<double, std::size_t>> ranked;
    std::vector<Pose> samples;
    std::vector<PathPoint> path;

    // get_final_path: the chain of motions from the start to `node`, then the Reeds-Shepp shot,
    // resampled exactly as they were checked.
    auto assemble = [&](int node, const rs::Path& shot, std::vector<PathPoint>& out) {
      std::vector<int> chain;
      for (int n = node; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent) chain.push_back(n);
      std::reverse(chain.begin(), chain.end());
      out.clear();
      out.push_back({root, 0.0, 1});
      for (std::size_t i = 1; i < chain.size(); ++i) {
        const Node& n = nodes[static_cast<std::size_t>(chain[i])];
        const Node& parent = nodes[static_cast<std::size_t>(n.parent)];
        simulate_motion(parent.pose, n.steer_rad, n.direction, c.motion_resolution_m, c.path_step_m,
                        c.vehicle, samples);
        for (const Pose& p : samples) out.push_back({p, n.steer_rad, n.direction});
      }
      const std::vector<PathPoint> tail =
          rs::interpolate(shot, nodes[static_cast<std::size_t>(node)].pose, radius, c.path_step_m,
                          c.vehicle.wheelbase);
      for (std::size_t i = 1; i < tail.size(); ++i) out.push_back(tail[i]);
      if (reversed) {
        // Point i of the driven path is reached by undoing the searched motion that reached the
        // driven point i - 1: same steering, opposite direction (filled downwards, so that
        // driven[i - 1] still holds the searched values when read).
        std::vector<PathPoint> driven(out.rbegin(), out.rend());
        for (std::size_t i = driven.size(); i-- > 1;) {
          driven[i].direction = -driven[i - 1].direction;
          driven[i].steer_rad = driven[i - 1].steer_rad;
        }
        out = std::move(driven);
        out.front().pose = start;  // the shot ends there up to rounding
      }
      // The start takes the direction of the first motion (get_final_path: direction[0] =
      // direction[1]).
      if (out.size() > 1) out[0].direction = out[1].direction;
      return chain.size() - 1;
    };

    int final_node = -1;
    rs::Path final_shot;
    std::size_t motions = 0;
    std::size_t until_shot = 0;  // expansions left before the next analytic expansion

    while (final_node < 0) {
      if (open.empty())
        return plan_failure(PlanStatus::NoPath,
                            "open list exhausted after " + std::to_string(stats_.expansions) +
                                " expansions (heuristic reaches " +
                                std::to_string(stats_.heuristic_cells) + " cells)",
                            t0);
      if (Clock::now() > deadline)
        return plan_failure(PlanStatus::Timeout,
                            "time budget " + std::to_string(options.time_budget_s) +
                                " s spent after " + std::to_string(stats_.expansions) +
                                " expansions (heuristic reaches " +
                                std::to_string(stats_.heuristic_cells) + " cells)",
                            t0);
      if (c.max_expansions > 0 && stats_.expansions >= static_cast<std::size_t>(c.max_expansions))
        return plan_failure(PlanStatus::NoPath,
                            "expansion budget " + std::to_string(c.max_expansions) + " spent", t0);
      const auto [f, key, id] = open.top();
      (void)f;
      open.pop();
      if (closed[static_cast<std::size_t>(key)] || best[static_cast<std::size_t>(key)] != id)
        continue;
      closed[static_cast<std::size_t>(key)] = 1;
      ++stats_.expansions;
      const Node current = nodes[static_cast<std::size_t>(id)];
      expanded.push_back({current.pose.x, current.pose.y});

      // analytic_expansion: the cheapest collision-free Reeds-Shepp path to the goal, if any.
      // Checking candidates in increasing cost order and stopping at the first free one gives the
      // same choice as the original's check-all-then-minimise, at a fraction of the checks. A
      // candidate free in the search's obstacles is accepted only if the whole path is free of
      // every obstacle, pose by pose as returned: "success" means what the evaluation means.
      if (until_shot == 0) {
        ++stats_.shots;
        candidates = rs::all_paths(current.pose, aim, radius);
        ranked.clear();
        for (std::size_t i = 0; i < candidates.size(); ++i) {
          rs::Path driven = candidates[i];  // as driven: backwards when searching from the goal
          if (reversed)
            for (int k = 0; k < driven.count; ++k)
              driven.segments[static_cast<std::size_t>(k)].length *= -1.0;
          ranked.push_back({detail::rs_path_cost(driven, c), i});
        }
        std::stable_sort(ranked.begin(), ranked.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        if (c.max_shot_candidates > 0 &&
            ranked.size() > static_cast<std::size_t>(c.max_shot_candidates))
          ranked.resize(static_cast<std::size_t>(c.max_shot_candidates));
        for (const auto& [cost, index] : ranked) {
          (void)cost;
          ++stats_.rs_candidates;
          if (rs_collides(candidates[index], current.pose, radius, c.path_step_m, checker))
            continue;
          motions = assemble(id, candidates[index], path);
          if (eval_first_collision(path, judge) != path.size()) {
            ++stats_.rejected_final;
            continue;
          }
          final_node = id;
          final_shot = candidates[index];
          break;
        }
        if (final_node >= 0) break;
        if (c.shot_spacing_m > 0.0) {
          int ix = 0, iy = 0;
          (void)key_of(current.pose, ix, iy);
          until_shot = static_cast<std::size_t>(
              std::min(1e6, std::ceil(grid_m(current.pose, ix, iy) / c.shot_spacing_m)));
        }
      } else {
        --until_shot;
      }

      // get_neighbors / calc_next_node: every steering value, forward then reverse.
      for (const double steer : steers) {
        for (const int direction : {1, -1}) {
          simulate_motion(current.pose, steer, direction, c.motion_resolution_m, c.path_step_m,
                          c.vehicle, samples);
          int ix = 0, iy = 0;
          const Pose& end = samples.back();
          if (!box.contains(box.cell(end.x), box.cell(end.y))) continue;  // verify_index
          if (any_collision(samples, checker)) continue;
          const int nkey = key_of(end, ix, iy);
          if (closed[static_cast<std::size_t>(nkey)]) continue;
          double added = 0.0;
          if (current.direction != 0 && direction != current.direction) added += c.switch_back_cost;
          added += c.steer_cost * std::abs(steer);
          added += c.steer_change_cost * std::abs(current.steer_rad - steer);
          const int driven = reversed ? -direction : direction;
          const double arc =
              c.motion_resolution_m * (driven < 0 && c.back_cost_on_motions ? c.back_cost : 1.0);
          const double g = current.g + added + arc;
          const int existing = best[static_cast<std::size_t>(nkey)];
          if (existing >= 0 && nodes[static_cast<std::size_t>(existing)].g <= g) continue;
          Node next;
          next.pose = end;
          next.steer_rad = steer;
          next.g = g;
          next.parent = id;
          next.key = nkey;
          next.direction = direction;
          const int next_id = static_cast<int>(nodes.size());
          nodes.push_back(next);
          ++stats_.nodes;
          best[static_cast<std::size_t>(nkey)] = next_id;
          open.push({f_of(next, ix, iy), nkey, next_id});
        }
      }
    }

    PlanResult result;
    result.status = PlanStatus::Success;
    result.path = std::move(path);
    result.message = std::to_string(stats_.expansions) + " expansions, " + std::to_string(motions) +
                     " motions + Reeds-Shepp " + final_shot.word() + ", heuristic reaches " +
                     std::to_string(stats_.heuristic_cells) + " cells";
    if (stats_.rejected_final > 0)
      result.message += ", " + std::to_string(stats_.rejected_final) +
                        " shot(s) rejected for obstacles beyond obstacle_radius_m";
    result.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return result;
  };

  PlanResult found = search(c.search_from_goal);
  // From the goal, a target with no room for one whole motion primitive (a parallel slot that fits
  // the car by centimetres) ends the search at once, while a shot from the start side can still
  // end there exactly: the start side is then searched in the remaining time.
  if (c.search_from_goal && found.status == PlanStatus::NoPath && Clock::now() < deadline) {
    const std::string from_goal = found.message;
    found = search(false);
    found.message = "from the goal: " + from_goal + "; from the start: " + found.message;
    found.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  found.expanded = std::move(expanded);
  return found;
}

}  // namespace parkbench
