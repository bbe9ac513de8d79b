#include "parkbench/learned/goal_shot.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "parkbench/core/error.hpp"

namespace parkbench {

void GoalShotConfig::validate() const {
  if (!(std::isfinite(radius_m) && radius_m > 0.0))
    throw Error(
        detail::field_message("GoalShotConfig", "radius_m", radius_m, "must be finite and > 0"));
  if (candidates < 1)
    throw Error(detail::field_message("GoalShotConfig", "candidates", candidates, "must be >= 1"));
  if (steer_levels < 1)
    throw Error(
        detail::field_message("GoalShotConfig", "steer_levels", steer_levels, "must be >= 1"));
  if (max_pivots < 0)
    throw Error(detail::field_message("GoalShotConfig", "max_pivots", max_pivots, "must be >= 0"));
}

std::optional<ShotPrimitives> find_shot_primitives(const ActionSet& actions) {
  ShotPrimitives p;
  for (std::size_t i = 0; i < kNumPrimitives; ++i) {
    const Control c = actions.control(i);
    const int index = static_cast<int>(i);
    if (c.dsteer_rad == 0.0 && c.ds_m > 0.0 && p.forward < 0) {
      p.forward = index;
      p.step_m = c.ds_m;
    } else if (c.dsteer_rad == 0.0 && c.ds_m < 0.0 && p.reverse < 0) {
      p.reverse = index;
    } else if (c.ds_m == 0.0 && c.dsteer_rad > 0.0 && p.steer_left < 0) {
      p.steer_left = index;
      p.steer_step_rad = c.dsteer_rad;
    } else if (c.ds_m == 0.0 && c.dsteer_rad < 0.0 && p.steer_right < 0) {
      p.steer_right = index;
    }
  }
  if (p.forward < 0 || p.reverse < 0 || p.steer_left < 0 || p.steer_right < 0) return std::nullopt;
  // Forward and reverse must cover the same distance, the steering steps the same angle, so
  // that a segment's step count does not depend on its direction.
  if (actions.control(static_cast<std::size_t>(p.reverse)).ds_m != -p.step_m ||
      actions.control(static_cast<std::size_t>(p.steer_right)).dsteer_rad != -p.steer_step_rad)
    return std::nullopt;
  return p;
}

ShotPrimitives require_shot_primitives(const ActionSet& actions, const std::string& owner) {
  const std::optional<ShotPrimitives> found = find_shot_primitives(actions);
  if (!found)
    throw Error(owner +
                ".goal_shot: the policy's action set lacks a forward or reverse "
                "primitive that keeps the steering, or a standstill steering primitive");
  return *found;
}

void shot_actions(const rs::Path& path, double arc_steer_rad, double steer_rad,
                  const ShotPrimitives& primitives, const VehicleParams& vehicle,
                  std::vector<int>& out) {
  out.clear();
  double steer = steer_rad;
  for (int i = 0; i < path.count; ++i) {
    const rs::Segment& segment = path.segments[static_cast<std::size_t>(i)];
    const double target = segment.type == rs::SegmentType::Left    ? arc_steer_rad
                          : segment.type == rs::SegmentType::Right ? -arc_steer_rad
                                                                   : 0.0;
    // Off the steering grid the last step overshoots; the simulation then judges the result.
    while (std::abs(target - steer) > 1e-9) {
      const bool up = target > steer;
      out.push_back(up ? primitives.steer_left : primitives.steer_right);
      const double next = steer + (up ? primitives.steer_step_rad : -primitives.steer_step_rad);
      steer = std::clamp(next, -vehicle.max_steer_rad, vehicle.max_steer_rad);
      if ((up && steer > target) || (!up && steer < target)) break;  // off the grid: overshoot
    }
    const long steps = std::max(1L, std::lround(std::abs(segment.length) / primitives.step_m));
    out.insert(out.end(), static_cast<std::size_t>(steps),
               segment.length > 0.0 ? primitives.forward : primitives.reverse);
  }
}

int shot_pivots(const rs::Path& path, int last_direction) {
  int pivots = 0;
  int direction = last_direction;
  for (int i = 0; i < path.count; ++i) {
    const int sign = path.segments[static_cast<std::size_t>(i)].length > 0.0 ? 1 : -1;
    if (direction != 0 && sign != direction) ++pivots;
    direction = sign;
  }
  return pivots;
}

bool goal_shot(const ParkingEnv& env, const ShotPrimitives& primitives,
               const GoalShotConfig& config, std::vector<int>& out) {
  return goal_shot(env, env.lookahead_state(), primitives, config, out);
}

bool goal_shot(const ParkingEnv& env, const LookaheadState& from, const ShotPrimitives& primitives,
               const GoalShotConfig& config, std::vector<int>& out) {
  const EnvConfig& cfg = env.config();
  const Pose& target = env.current_world().scenario().target;
  const Point2 c = geometric_center(from.vehicle.pose, cfg.vehicle);
  const Point2 t = geometric_center(target, cfg.vehicle);
  if (std::hypot(c.x - t.x, c.y - t.y) > config.radius_m) return false;

  struct Ranked {
    int pivots;
    double length;
    std::size_t index;
    double arc_steer_rad;
  };
  std::vector<rs::Path> paths;
  std::vector<Ranked> ranked;
  for (int level = 0; level < config.steer_levels; ++level) {
    const double steer = cfg.vehicle.max_steer_rad - level * primitives.steer_step_rad;
    if (steer <= 1e-9) break;
    const double radius = cfg.vehicle.wheelbase / std::tan(steer);
    for (const rs::Path& path : rs::all_paths(from.vehicle.pose, target, radius)) {
      ranked.push_back(
          {shot_pivots(path, from.last_direction), path.total_length, paths.size(), steer});
      paths.push_back(path);
    }
  }
  std::sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    if (a.pivots != b.pivots) return a.pivots < b.pivots;
    if (a.length != b.length) return a.length < b.length;
    return a.index < b.index;
  });
  int tried = 0;
  double last_length = -1.0;
  for (const Ranked& r : ranked) {
    if (tried >= config.candidates || r.pivots > config.max_pivots) break;
    if (std::abs(r.length - last_length) < 1e-9) continue;  // a duplicate of the last word
    last_length = r.length;
    ++tried;
    shot_actions(paths[r.index], r.arc_steer_rad, from.vehicle.steer_rad, primitives, cfg.vehicle,
                 out);
    // The empty word (already on the target pose, straight wheels): the env judges the goal only
    // after a step, and a standstill steering step keeps the pose.
    if (out.empty()) out.push_back(primitives.steer_left);
    // The rounded steps may end a little short or long: the goal test decides, with up to two
    // more steps of the last motion.
    const int last = out.back();
    out.push_back(last);
    out.push_back(last);
    LookaheadState s = from;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const Outcome outcome = env.simulate(s, out[k]).outcome;
      if (outcome == Outcome::Running) continue;
      if (outcome == Outcome::Goal) {
        out.resize(k + 1);
        return true;
      }
      break;  // a crash, or the step limit
    }
  }
  return false;
}

std::optional<rs::Path> exact_goal_shot(const LookaheadState& from, const Pose& target,
                                        const VehicleParams& vehicle, int max_pivots,
                                        const HybridAStarConfig& costs,
                                        const CollisionChecker& checker) {
  const double radius = vehicle.min_turning_radius();
  const std::vector<rs::Path> candidates = rs::all_paths(from.vehicle.pose, target, radius);
  std::vector<std::pair<double, std::size_t>> ranked;
  ranked.reserve(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (shot_pivots(candidates[i], from.last_direction) <= max_pivots)
      ranked.emplace_back(detail::rs_path_cost(candidates[i], costs), i);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [cost, index] : ranked) {
    (void)cost;
    if (!detail::rs_collides(candidates[index], from.vehicle.pose, radius, costs.path_step_m,
                             checker))
      return candidates[index];
  }
  return std::nullopt;
}

void append_exact_shot(std::vector<PathPoint>& path, const rs::Path& curves,
                       const VehicleParams& vehicle, const HybridAStarConfig& costs) {
  const std::vector<PathPoint> tail = rs::interpolate(
      curves, path.back().pose, vehicle.min_turning_radius(), costs.path_step_m, vehicle.wheelbase);
  path.insert(path.end(), tail.begin() + 1, tail.end());
}

bool finish_on_target(std::vector<PathPoint>& path, const Pose& target, double back_m,
                      const VehicleParams& vehicle, int max_pivots, const HybridAStarConfig& costs,
                      const CollisionChecker& checker) {
  if (path.size() < 2) return false;
  const Pose& end = path.back().pose;
  if (end.x == target.x && end.y == target.y && end.heading_rad == target.heading_rad) return false;
  // Back along the path, the latest pose first: the shortest stretch driven again.
  double driven_m = 0.0;
  for (std::size_t i = path.size() - 1; i-- > 0;) {
    const PathPoint& p = path[i];
    const PathPoint& next = path[i + 1];
    driven_m += std::hypot(next.pose.x - p.pose.x, next.pose.y - p.pose.y);
    if (driven_m > back_m) break;
    LookaheadState from;
    from.vehicle.pose = p.pose;
    from.vehicle.steer_rad = p.steer_rad;
    from.last_direction = next.direction;  // the way the car moved on from p
    const std::optional<rs::Path> curves =
        exact_goal_shot(from, target, vehicle, max_pivots, costs, checker);
    if (!curves) continue;
    path.resize(i + 1);
    append_exact_shot(path, *curves, vehicle, costs);
    return true;
  }
  return false;
}

}  // namespace parkbench
