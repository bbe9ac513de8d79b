#include "parkbench/planners/primitive_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <queue>
#include <unordered_map>

#include "parkbench/core/error.hpp"
#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/planners/holonomic_heuristic.hpp"

namespace parkbench {

void PrimitiveSearchConfig::validate() const {
  auto positive = [](const char* field, double value) {
    if (!(std::isfinite(value) && value > 0.0))
      throw Error(detail::field_message("PrimitiveSearchConfig", field, value, "must be > 0"));
  };
  positive("xy_resolution_m", xy_resolution_m);
  positive("yaw_resolution_deg", yaw_resolution_deg);
  positive("step_cost", step_cost);
  positive("reverse_factor", reverse_factor);
  positive("heuristic_resolution_m", heuristic_resolution_m);
  if (move_repeat < 1 || move_repeat > 64)
    throw Error(detail::field_message("PrimitiveSearchConfig", "move_repeat", move_repeat,
                                      "must be in 1..64"));
  if (!(std::isfinite(switch_cost) && switch_cost >= 0.0))
    throw Error(
        detail::field_message("PrimitiveSearchConfig", "switch_cost", switch_cost, "must be >= 0"));
  if (!(std::isfinite(heuristic_weight) && heuristic_weight >= 1.0))
    throw Error(detail::field_message("PrimitiveSearchConfig", "heuristic_weight", heuristic_weight,
                                      "must be >= 1"));
  if (!(std::isfinite(heuristic_clearance_m) && heuristic_clearance_m >= 0.0))
    throw Error(detail::field_message("PrimitiveSearchConfig", "heuristic_clearance_m",
                                      heuristic_clearance_m, "must be >= 0"));
  if (max_expansions <= 0)
    throw Error(detail::field_message("PrimitiveSearchConfig", "max_expansions", max_expansions,
                                      "must be > 0"));
}

namespace {

struct Node {
  VehicleState state;
  int direction{0};  // sign of the last motion
  double g{0.0};
  int parent{-1};
  int action{-1};  // primitive of the expansion that reached this node
  int repeat{0};   // ...and how many times it was applied
};

struct Open {
  double f;
  std::uint64_t order;  // FIFO among equal f: deterministic
  int node;
  bool operator>(const Open& o) const { return f > o.f || (f == o.f && order > o.order); }
};

// The env's goal test (env.cpp): geometric-centre distance and heading difference.
bool at_goal(const VehicleState& s, const Scenario& scenario, const EnvConfig& env,
             const Point2& goal_centre) {
  const Point2 c = geometric_center(s.pose, env.vehicle);
  return std::hypot(c.x - goal_centre.x, c.y - goal_centre.y) <= env.goal_position_tol_m &&
         std::abs(angle_diff(s.pose.heading_rad, scenario.target.heading_rad)) <=
             env.goal_heading_tol_rad;
}

}  // namespace

PrimitiveSearchResult search_primitives(const World& world, const EnvConfig& env,
                                        const VehicleState& start, int start_direction,
                                        const PrimitiveSearchConfig& config, double time_budget_s) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  PrimitiveSearchResult result;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.time_s = elapsed();
    return result;
  };
  const Scenario& scenario = world.scenario();
  if (!is_finite(start.pose) || !std::isfinite(start.steer_rad))
    return finish(PlanStatus::InvalidInput, "start state is not finite");
  if (world.checker().collides(start.pose))
    return finish(PlanStatus::StartInCollision, "the start pose collides with an obstacle");
  const Point2 goal_centre = geometric_center(scenario.target, env.vehicle);
  if (at_goal(start, scenario, env, goal_centre)) return finish(PlanStatus::Success, "");

  const Bounds& bounds = world.bounds();
  const GridBox box = GridBox::around(scenario.obstacle_points,
                                      {{bounds.min_x, bounds.min_y},
                                       {bounds.max_x, bounds.max_y},
                                       {scenario.target.x, scenario.target.y}},
                                      config.heuristic_resolution_m);
  const HolonomicHeuristic holonomic(box, scenario.obstacle_points,
                                     {scenario.target.x, scenario.target.y},
                                     config.heuristic_clearance_m);
  const double step_m = env.actions.control(1).ds_m;  // displacement of one driving primitive
  const double radius = env.vehicle.wheelbase / std::tan(env.vehicle.max_steer_rad);
  // Both parts are lower bounds on the primitive steps still needed (in step units).
  auto heuristic = [&](const VehicleState& s) {
    const auto rs = rs::shortest_path(s.pose, scenario.target, radius);
    double h = rs ? rs->total_length : 0.0;
    const double cells = holonomic.cost_at({s.pose.x, s.pose.y});
    if (std::isfinite(cells)) h = std::max(h, cells * config.heuristic_resolution_m);
    return std::max(0.0, h - env.goal_position_tol_m) / step_m * config.step_cost;
  };

  const double steer_unit = deg_to_rad(env.actions.primitives[0].dsteer_deg == 0.0
                                           ? 8.0
                                           : std::abs(env.actions.primitives[0].dsteer_deg));
  const double yaw_bin = deg_to_rad(config.yaw_resolution_deg);
  auto key = [&](const VehicleState& s, int direction) {
    const auto ix = static_cast<std::uint64_t>(
        std::lround((s.pose.x - bounds.min_x) / config.xy_resolution_m) & 0xFFFF);
    const auto iy = static_cast<std::uint64_t>(
        std::lround((s.pose.y - bounds.min_y) / config.xy_resolution_m) & 0xFFFF);
    const auto iyaw =
        static_cast<std::uint64_t>(std::lround((s.pose.heading_rad + kPi) / yaw_bin) & 0x3FF);
    const auto isteer =
        static_cast<std::uint64_t>((std::lround(s.steer_rad / steer_unit) + 64) & 0x7F);
    const auto idir = static_cast<std::uint64_t>(direction + 1);
    return ix | (iy << 16) | (iyaw << 32) | (isteer << 42) | (idir << 49);
  };

  std::vector<Node> nodes;
  nodes.reserve(1 << 16);
  std::unordered_map<std::uint64_t, double> best_g;  // cheapest g pushed per cell
  std::priority_queue<Open, std::vector<Open>, std::greater<Open>> open;
  std::uint64_t order = 0;
  nodes.push_back({start, start_direction, 0.0, -1, -1, 0});
  best_g[key(start, start_direction)] = 0.0;
  open.push({config.heuristic_weight * heuristic(start), order++, 0});

  auto reconstruct = [&](int node, int goal_action, int goal_repeat) {
    std::vector<int> reversed;
    for (int i = 0; i < goal_repeat; ++i) reversed.push_back(goal_action);
    for (int n = node; nodes[static_cast<std::size_t>(n)].parent >= 0;
         n = nodes[static_cast<std::size_t>(n)].parent) {
      const Node& nd = nodes[static_cast<std::size_t>(n)];
      for (int i = 0; i < nd.repeat; ++i) reversed.push_back(nd.action);
    }
    result.actions.assign(reversed.rbegin(), reversed.rend());
  };

  while (!open.empty()) {
    const Open top = open.top();
    open.pop();
    const Node current = nodes[static_cast<std::size_t>(top.node)];
    if (current.g > best_g[key(current.state, current.direction)]) continue;  // stale entry
    if (++result.expansions > static_cast<std::size_t>(config.max_expansions))
      return finish(PlanStatus::NoPath,
                    "no path within " + std::to_string(config.max_expansions) + " expansions");
    if ((result.expansions & 255) == 0 && elapsed() > time_budget_s)
      return finish(PlanStatus::Timeout, "time budget exceeded after " +
                                             std::to_string(result.expansions) + " expansions");
    for (int action = 0; action < static_cast<int>(kNumPrimitives); ++action) {
      const Control control = env.actions.control(static_cast<std::size_t>(action));
      const int direction = motion_sign(control.ds_m);
      // Driving primitives run one chunk; steering-only ones run 1.. steps, each its own child,
      // and stop at the steering limit (a further step would be idle).
      const int limit = direction != 0 ? config.move_repeat : 4;
      VehicleState s = current.state;
      double g = current.g;
      if (direction != 0 && current.direction != 0 && direction != current.direction)
        g += config.switch_cost;
      const double step = config.step_cost * (direction < 0 ? config.reverse_factor : 1.0);
      for (int k = 1; k <= limit; ++k) {
        const VehicleState next = bicycle_step(s, control, env.vehicle);
        if (direction == 0 && next.steer_rad == s.steer_rad) break;  // idle: nothing to gain
        s = next;
        g += step;
        if (direction != 0 &&
            (world.checker().collides(s.pose) || !bounds.contains({s.pose.x, s.pose.y})))
          break;
        if (at_goal(s, scenario, env, goal_centre)) {
          reconstruct(top.node, action, k);
          return finish(PlanStatus::Success, "");
        }
        if (direction != 0 && k < limit) continue;  // a driving child is the whole chunk
        const int child_direction = direction != 0 ? direction : current.direction;
        const std::uint64_t child_key = key(s, child_direction);
        auto it = best_g.find(child_key);
        if (it != best_g.end() && it->second <= g) continue;
        best_g[child_key] = g;
        nodes.push_back({s, child_direction, g, top.node, action, k});
        open.push({g + config.heuristic_weight * heuristic(s), order++,
                   static_cast<int>(nodes.size()) - 1});
      }
    }
  }
  return finish(PlanStatus::NoPath,
                "open list exhausted after " + std::to_string(result.expansions) + " expansions");
}

PrimitiveAStar::PrimitiveAStar(const PrimitiveSearchConfig& config, const EnvConfig& env)
    : config_(config), env_(env) {
  config_.validate();
  env_.validate();
}

PlanResult PrimitiveAStar::plan(const Scenario& scenario, const PlanOptions& options) {
  PlanResult result;
  if (const std::string why = invalid_plan_input(scenario, options); !why.empty()) {
    result.status = PlanStatus::InvalidInput;
    result.message = why;
    return result;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto world = std::make_shared<const World>(scenario, env_);
  VehicleState start;
  start.pose = scenario.start;
  const PrimitiveSearchResult found =
      search_primitives(*world, env_, start, 0, config_, options.time_budget_s);
  result.status = found.status;
  result.message = found.message;
  if (found.status == PlanStatus::Success) {
    // Replay in the env itself: the path is what ParkingEnv does with these actions.
    EnvConfig replay_config = env_;
    replay_config.max_episode_steps = static_cast<int>(found.actions.size()) + 1;
    ParkingEnv replay(WorldSet{world}, replay_config);
    StepResult r;
    ResetOptions reset;
    reset.scenario_index = 0;
    reset.start = scenario.start;
    replay.reset(0, reset, r);
    for (int a : found.actions) replay.step(&a, r);
    if (r.info.outcome != Outcome::Goal) {
      result.status = PlanStatus::NoPath;
      result.message =
          std::string("replay of the searched actions ended in ") + to_string(r.info.outcome);
    }
    int direction = 1;
    for (const TrajectoryPoint& p : replay.trajectory()) {
      if (p.direction != 0) direction = p.direction;
      result.path.push_back({p.state.pose, p.state.steer_rad, direction});
    }
  }
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace parkbench
