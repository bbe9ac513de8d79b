// One Hybrid A* search (detail/hybrid_astar_search.hpp), structured as PythonRobotics'
// hybrid_a_star.py: its steps are the methods of Search, named as there.
#include "parkbench/planners/detail/hybrid_astar_search.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <queue>
#include <string>
#include <tuple>
#include <utility>

#include "parkbench/core/bicycle_model.hpp"
#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/score/metrics.hpp"

namespace parkbench::detail {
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

//! One Hybrid A* search, from the start or (reversed) from the goal: PythonRobotics'
//! hybrid_a_star_planning, its steps as methods named as there. Searching from the goal, the
//! tight part (leaving the slot) is searched and the shot goes to the start, in the open aisle,
//! where it rarely hits anything. Motions are reversible, so the path found is driven backwards:
//! its directions flip.
class Search {
public:
  //! `stats` and `expanded` accumulate over the searches of one plan.
  Search(const HybridSearchSetup& setup, bool reversed, HybridAStarStats& stats,
         std::vector<Point2>& expanded);
  PlanResult run();

private:
  int calc_index(const Pose& p, int& ix, int& iy) const;
  double grid_distance_m(const Pose& p, int ix, int iy) const;
  double calc_cost(const Node& n, int ix, int iy) const;
  void push_root();
  std::optional<PlanResult> stop_reason() const;
  bool analytic_expansion(int id, const Node& current);
  void schedule_next_shot(const Node& current);
  void get_neighbors(int id, const Node& current);
  std::size_t get_final_path(int node, const rs::Path& shot, std::vector<PathPoint>& out);
  PlanResult found_path();
  PlanResult failure(PlanStatus status, const std::string& message) const {
    return plan_failure(status, message, s_.t0);
  }
  //! " after N expansions (heuristic reaches M cells)", for the failures' messages.
  std::string progress_text() const;

  const HybridSearchSetup& s_;
  const HybridAStarConfig& c_;
  const bool reversed_;
  const bool rs_grid_;
  const Pose root_, aim_;
  const HolonomicHeuristic heuristic_;
  const double radius_;
  const int min_yaw_, max_yaw_;
  const std::size_t xy_cells_;
  HybridAStarStats& stats_;
  std::vector<Point2>& expanded_;

  std::vector<Node> nodes_;
  std::vector<int> best_;                     // the open node of each cell
  std::vector<unsigned char> closed_;         // per cell
  using Item = std::tuple<double, int, int>;  // (f, key, node): ties by index as heapq's tuples
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open_;
  const std::vector<double> steers_;
  // Buffers reused over the expansions.
  std::vector<rs::Path> candidates_;
  std::vector<std::pair<double, std::size_t>> ranked_;
  std::vector<Pose> samples_;
  std::vector<PathPoint> path_;

  int final_node_{-1};
  rs::Path final_shot_{};
  std::size_t motions_{0};
  std::size_t until_shot_{0};  // expansions left before the next analytic expansion
};

Search::Search(const HybridSearchSetup& setup, bool reversed, HybridAStarStats& stats,
               std::vector<Point2>& expanded)
    : s_(setup),
      c_(setup.config),
      reversed_(reversed),
      rs_grid_(setup.config.heuristic == HybridHeuristic::ReedsSheppGrid),
      root_(reversed ? setup.goal : setup.start),
      aim_(reversed ? setup.start : setup.goal),
      heuristic_(setup.box, setup.points, {aim_.x, aim_.y}, c_.heuristic_robot_radius(), rs_grid_,
                 setup.deadline),
      radius_(c_.vehicle.min_turning_radius()),
      min_yaw_(static_cast<int>(std::lround(-kPi / c_.yaw_resolution_rad)) - 1),
      max_yaw_(static_cast<int>(std::lround(kPi / c_.yaw_resolution_rad))),
      xy_cells_(static_cast<std::size_t>(setup.box.width()) *
                static_cast<std::size_t>(setup.box.height())),
      stats_(stats),
      expanded_(expanded),
      steers_(detail::steering_values(c_)) {}

PlanResult Search::run() {
  stats_.heuristic_cells = heuristic_.reachable_cells();
  if (heuristic_.timed_out())
    return failure(PlanStatus::Timeout, "time budget " + std::to_string(s_.time_budget_s) +
                                            " s spent building the holonomic heuristic (" +
                                            std::to_string(s_.box.width()) + " x " +
                                            std::to_string(s_.box.height()) + " cells)");
  const std::size_t keys = xy_cells_ * static_cast<std::size_t>(max_yaw_ - min_yaw_ + 1);
  best_.assign(keys, -1);
  closed_.assign(keys, 0);
  push_root();
  while (true) {
    if (std::optional<PlanResult> stop = stop_reason()) return std::move(*stop);
    const auto [f, key, id] = open_.top();
    (void)f;
    open_.pop();
    if (closed_[static_cast<std::size_t>(key)] || best_[static_cast<std::size_t>(key)] != id)
      continue;
    closed_[static_cast<std::size_t>(key)] = 1;
    ++stats_.expansions;
    const Node current = nodes_[static_cast<std::size_t>(id)];  // a copy: nodes_ grows below
    expanded_.push_back({current.pose.x, current.pose.y});
    if (until_shot_ == 0) {
      if (analytic_expansion(id, current)) return found_path();
      schedule_next_shot(current);
    } else {
      --until_shot_;
    }
    get_neighbors(id, current);
  }
}

// calc_index: (yaw, y, x) flattened.
int Search::calc_index(const Pose& p, int& ix, int& iy) const {
  const GridBox& box = s_.box;
  ix = box.cell(p.x);
  iy = box.cell(p.y);
  const int iyaw = static_cast<int>(std::lround(p.heading_rad / c_.yaw_resolution_rad));
  return static_cast<int>(static_cast<std::size_t>(iyaw - min_yaw_) * xy_cells_ +
                          static_cast<std::size_t>(iy - box.min_y) * box.width() +
                          static_cast<std::size_t>(ix - box.min_x));
}

// Grid distance to the aim in metres (the shot schedule's measure); the Reeds-Shepp length where
// the grid has no value.
double Search::grid_distance_m(const Pose& p, int ix, int iy) const {
  const double h = heuristic_.cost(ix, iy);
  if (std::isfinite(h)) return h * c_.xy_resolution_m;
  const auto shortest = rs::shortest_path(p, aim_, radius_);
  return shortest ? shortest->total_length : kUnreachablePenalty;
}

// calc_cost: g + H_COST * h, or a huge penalty where the heuristic has no value. The
// Reeds-Shepp-grid heuristic is in metres: the larger of the obstacle-free Reeds-Shepp length
// (it knows the turning radius and the heading) and the grid distance (it knows the obstacles).
double Search::calc_cost(const Node& n, int ix, int iy) const {
  const double h = heuristic_.cost(ix, iy);
  if (!rs_grid_) return n.g + (std::isfinite(h) ? c_.heuristic_cost * h : kUnreachablePenalty);
  const auto shortest = rs::shortest_path(n.pose, aim_, radius_);
  const double rs_m = shortest ? shortest->total_length : 0.0;
  const double estimate =
      std::isfinite(h) ? std::max(rs_m, h * c_.xy_resolution_m) : rs_m + kUnreachableMetres;
  return n.g + c_.heuristic_cost * estimate;
}

void Search::push_root() {
  Node n;
  n.pose = root_;
  // The original counts the start as driving forward; from the goal, no direction is set.
  n.direction = reversed_ ? 0 : 1;
  int ix = 0, iy = 0;
  n.key = calc_index(root_, ix, iy);
  nodes_.push_back(n);
  best_[static_cast<std::size_t>(n.key)] = 0;
  open_.push({calc_cost(n, ix, iy), n.key, 0});
}

std::string Search::progress_text() const {
  return " after " + std::to_string(stats_.expansions) + " expansions (heuristic reaches " +
         std::to_string(stats_.heuristic_cells) + " cells)";
}

//! Why the search ends before the next pop: the open list exhausted, the time or the expansion
//! budget spent; nothing while it goes on.
std::optional<PlanResult> Search::stop_reason() const {
  if (open_.empty()) return failure(PlanStatus::NoPath, "open list exhausted" + progress_text());
  if (Clock::now() > s_.deadline)
    return failure(PlanStatus::Timeout, "time budget " + std::to_string(s_.time_budget_s) +
                                            " s spent" + progress_text());
  if (c_.max_expansions > 0 && stats_.expansions >= static_cast<std::size_t>(c_.max_expansions))
    return failure(PlanStatus::NoPath,
                   "expansion budget " + std::to_string(c_.max_expansions) + " spent");
  return std::nullopt;
}

// analytic_expansion: the cheapest collision-free Reeds-Shepp path to the aim, if any. Checking
// candidates in increasing cost order and stopping at the first free one gives the same choice
// as the original's check-all-then-minimise, at a fraction of the checks. A candidate free in
// the search's obstacles is accepted only if the whole path is free of every obstacle, pose by
// pose as returned: "success" means what the evaluation means. True when one is accepted.
bool Search::analytic_expansion(int id, const Node& current) {
  ++stats_.shots;
  candidates_ = rs::all_paths(current.pose, aim_, radius_);
  ranked_.clear();
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    rs::Path driven = candidates_[i];  // as driven: backwards when searching from the goal
    if (reversed_)
      for (int k = 0; k < driven.count; ++k)
        driven.segments[static_cast<std::size_t>(k)].length *= -1.0;
    ranked_.push_back({detail::rs_path_cost(driven, c_), i});
  }
  std::stable_sort(ranked_.begin(), ranked_.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  if (c_.max_shot_candidates > 0 &&
      ranked_.size() > static_cast<std::size_t>(c_.max_shot_candidates))
    ranked_.resize(static_cast<std::size_t>(c_.max_shot_candidates));
  for (const auto& [cost, index] : ranked_) {
    (void)cost;
    ++stats_.rs_candidates;
    if (rs_collides(candidates_[index], current.pose, radius_, c_.path_step_m, s_.checker))
      continue;
    motions_ = get_final_path(id, candidates_[index], path_);
    if (score::first_collision(path_, s_.judge) != path_.size()) {
      ++stats_.rejected_final;
      continue;
    }
    final_node_ = id;
    final_shot_ = candidates_[index];
    return true;
  }
  return false;
}

//! After a failed shot: the next one comes shot_spacing_m of grid distance closer to the aim.
void Search::schedule_next_shot(const Node& current) {
  if (!(c_.shot_spacing_m > 0.0)) return;
  int ix = 0, iy = 0;
  (void)calc_index(current.pose, ix, iy);
  until_shot_ = static_cast<std::size_t>(
      std::min(1e6, std::ceil(grid_distance_m(current.pose, ix, iy) / c_.shot_spacing_m)));
}

// get_neighbors / calc_next_node: every steering value, forward then reverse.
void Search::get_neighbors(int id, const Node& current) {
  for (const double steer : steers_) {
    for (const int direction : {1, -1}) {
      simulate_motion(current.pose, steer, direction, c_.motion_resolution_m, c_.path_step_m,
                      c_.vehicle, samples_);
      int ix = 0, iy = 0;
      const Pose& end = samples_.back();
      if (!s_.box.contains(s_.box.cell(end.x), s_.box.cell(end.y))) continue;  // verify_index
      if (any_collision(samples_, s_.checker)) continue;
      const int nkey = calc_index(end, ix, iy);
      if (closed_[static_cast<std::size_t>(nkey)]) continue;
      double added = 0.0;
      if (current.direction != 0 && direction != current.direction) added += c_.switch_back_cost;
      added += c_.steer_cost * std::abs(steer);
      added += c_.steer_change_cost * std::abs(current.steer_rad - steer);
      const int driven = reversed_ ? -direction : direction;
      const double arc =
          c_.motion_resolution_m * (driven < 0 && c_.back_cost_on_motions ? c_.back_cost : 1.0);
      const double g = current.g + added + arc;
      const int existing = best_[static_cast<std::size_t>(nkey)];
      if (existing >= 0 && nodes_[static_cast<std::size_t>(existing)].g <= g) continue;
      Node next;
      next.pose = end;
      next.steer_rad = steer;
      next.g = g;
      next.parent = id;
      next.key = nkey;
      next.direction = direction;
      const int next_id = static_cast<int>(nodes_.size());
      nodes_.push_back(next);
      ++stats_.nodes;
      best_[static_cast<std::size_t>(nkey)] = next_id;
      open_.push({calc_cost(next, ix, iy), nkey, next_id});
    }
  }
}

// get_final_path: the chain of motions from the root to `node`, then the Reeds-Shepp shot,
// resampled exactly as they were checked; returns the number of motions.
std::size_t Search::get_final_path(int node, const rs::Path& shot, std::vector<PathPoint>& out) {
  std::vector<int> chain;
  for (int n = node; n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent) chain.push_back(n);
  std::reverse(chain.begin(), chain.end());
  out.clear();
  out.push_back({root_, 0.0, 1});
  for (std::size_t i = 1; i < chain.size(); ++i) {
    const Node& n = nodes_[static_cast<std::size_t>(chain[i])];
    const Node& parent = nodes_[static_cast<std::size_t>(n.parent)];
    simulate_motion(parent.pose, n.steer_rad, n.direction, c_.motion_resolution_m, c_.path_step_m,
                    c_.vehicle, samples_);
    for (const Pose& p : samples_) out.push_back({p, n.steer_rad, n.direction});
  }
  const std::vector<PathPoint> tail =
      rs::interpolate(shot, nodes_[static_cast<std::size_t>(node)].pose, radius_, c_.path_step_m,
                      c_.vehicle.wheelbase);
  for (std::size_t i = 1; i < tail.size(); ++i) out.push_back(tail[i]);
  if (reversed_) {
    // Point i of the driven path is reached by undoing the searched motion that reached the
    // driven point i - 1: same steering, opposite direction (filled downwards, so that
    // driven[i - 1] still holds the searched values when read).
    std::vector<PathPoint> driven(out.rbegin(), out.rend());
    for (std::size_t i = driven.size(); i-- > 1;) {
      driven[i].direction = -driven[i - 1].direction;
      driven[i].steer_rad = driven[i - 1].steer_rad;
    }
    out = std::move(driven);
    out.front().pose = s_.start;  // the shot ends there up to rounding
  }
  // The start takes the direction of the first motion (get_final_path: direction[0] =
  // direction[1]).
  if (out.size() > 1) out[0].direction = out[1].direction;
  return chain.size() - 1;
}

PlanResult Search::found_path() {
  PlanResult result;
  result.status = PlanStatus::Success;
  result.path = std::move(path_);
  result.message = std::to_string(stats_.expansions) + " expansions, " + std::to_string(motions_) +
                   " motions + Reeds-Shepp " + final_shot_.word() + ", heuristic reaches " +
                   std::to_string(stats_.heuristic_cells) + " cells";
  if (stats_.rejected_final > 0)
    result.message += ", " + std::to_string(stats_.rejected_final) +
                      " shot(s) rejected for obstacles beyond obstacle_radius_m";
  result.time_s = std::chrono::duration<double>(Clock::now() - s_.t0).count();
  return result;
}

}  // namespace

// The same poses as rs::interpolate, computed one by one (each closed-form from its segment's
// start), every 8th first, so that a blocked candidate, the common case, costs a few poses
// instead of all of them.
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

PlanResult hybrid_astar_search(const HybridSearchSetup& setup, bool from_goal,
                               HybridAStarStats& stats, std::vector<Point2>& expanded) {
  return Search(setup, from_goal, stats, expanded).run();
}

}  // namespace parkbench::detail
