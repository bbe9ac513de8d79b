// RolloutFromTarget (paper section 3.2, Figure 2b, Algorithm 1): spawn start poses that are
// feasible by construction, by driving the car out of its slot with the bicycle model.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "parkbench/env/curriculum.hpp"

namespace parkbench {
namespace {

struct Spawner {
  const World& world;
  const VehicleParams& vehicle;
  const RolloutConfig& config;
  Rng& rng;
  Pose target;

  bool valid(const Pose& pose) const {
    return world.bounds().contains({pose.x, pose.y}) && !world.checker().collides(pose);
  }
  double distance(const Pose& pose) const {
    return std::hypot(pose.x - target.x, pose.y - target.y);
  }
  double heading_dev_deg(const Pose& pose) const {
    return rad_to_deg(std::abs(angle_diff(pose.heading_rad, target.heading_rad)));
  }
  //! A steering target on the primitives' grid (multiples of steer_step within +-max).
  double random_steer() {
    const double step = deg_to_rad(config.steer_step_deg);
    const int k = static_cast<int>(std::floor(vehicle.max_steer_rad / step + 1e-9));
    const int pick = static_cast<int>(rng.below(static_cast<std::uint64_t>(2 * k + 1))) - k;
    return std::clamp(pick * step, -vehicle.max_steer_rad, vehicle.max_steer_rad);
  }
};

struct Candidate {
  Pose pose{};
  double score{std::numeric_limits<double>::infinity()};  // lower is better
  double distance{0.0};
};

//! Drives out of the slot; returns the first pose at distance >= goal (heading accepted), or
//! the best candidate seen over all attempts. A blocked step (collision, out of bounds, or the
//! goal distance reached with a heading outside the stage's limit) backs the car up a random
//! stretch along its own path and continues with a fresh random segment: a cheap depth-first
//! search that gets round the corner of a tight aisle where straight retries keep failing.
Pose drive_out(Spawner& sp, const CurriculumStage& stage, bool check_heading, SpawnInfo& info) {
  const RolloutConfig& cfg = sp.config;
  // The distance grows by at most one step per step, so stopping at the first pose beyond a goal
  // drawn from [min, max - step] lands inside [min, max].
  const double lo = stage.min_distance_m;
  const double hi = std::max(lo, stage.max_distance_m - cfg.step_m);
  const double goal = sp.rng.uniform(lo, hi);
  const long step_budget = static_cast<long>((cfg.path_factor * goal + 2.0) / cfg.step_m);
  const long max_rewind = std::max(1L, static_cast<long>(cfg.max_rewind_m / cfg.step_m));
  const double steer_step = deg_to_rad(cfg.steer_step_deg);
  auto heading_ok = [&](const Pose& p) {
    return !check_heading || sp.heading_dev_deg(p) <= stage.max_heading_deg;
  };
  // The path of the current attempt; thread_local keeps its capacity between calls, so that a
  // spawn (which VectorEnv runs inside step() on auto-reset) does not allocate once warm.
  thread_local std::vector<VehicleState> path;

  Candidate best;
  best.pose = sp.target;
  for (int attempt = 1; attempt <= cfg.max_attempts; ++attempt) {
    info.attempts = attempt;
    path.clear();
    path.push_back({sp.target, 0.0});
    int blocked = 0;
    int direction = +1;  // leave forward: the slot is entered in reverse (rear-in)
    double segment_left = sp.rng.uniform(cfg.min_segment_m, cfg.max_segment_m);
    double steer_goal = sp.random_steer();
    auto new_segment = [&](double reverse_probability) {
      direction = sp.rng.uniform() < reverse_probability ? -1 : +1;
      segment_left = sp.rng.uniform(cfg.min_segment_m, cfg.max_segment_m);
      steer_goal = sp.random_steer();
    };
    auto back_up = [&] {
      const long n = 1 + static_cast<long>(sp.rng.below(static_cast<std::uint64_t>(max_rewind)));
      const long keep = std::max(1L, static_cast<long>(path.size()) - n);
      path.resize(static_cast<std::size_t>(keep));
      new_segment(cfg.reverse_probability);
    };
    for (long budget = step_budget; budget > 0; --budget) {
      if (segment_left <= 0.0) new_segment(cfg.reverse_probability);
      const VehicleState& state = path.back();
      const double dsteer = std::clamp(steer_goal - state.steer_rad, -steer_step, steer_step);
      const VehicleState next = bicycle_step(state, {direction * cfg.step_m, dsteer}, sp.vehicle);
      if (!sp.valid(next.pose)) {
        if (++blocked > cfg.max_blocked) break;
        back_up();
        continue;
      }
      path.push_back(next);
      segment_left -= cfg.step_m;
      const double d = sp.distance(next.pose);
      if (heading_ok(next.pose)) {
        const double outside =
            std::max(0.0, stage.min_distance_m - d) + std::max(0.0, d - stage.max_distance_m);
        const double score = outside * 1e3 + std::abs(d - goal);
        if (score < best.score) best = {next.pose, score, d};
      }
      if (d >= goal) {
        if (heading_ok(next.pose)) {
          info.distance_m = d;
          return next.pose;
        }
        if (++blocked > cfg.max_blocked) break;  // turned too far for this stage: back up
        back_up();
      }
    }
  }
  info.fallback = true;
  info.distance_m = best.distance;
  return best.pose;
}

}  // namespace

VehicleState rollout_from_target(const World& world, const CurriculumStage& stage,
                                 const RolloutConfig& config, Rng& rng, SpawnInfo* info) {
  SpawnInfo local;
  SpawnInfo& out = info ? *info : local;
  out = SpawnInfo{};
  const Scenario& scenario = world.scenario();
  if (stage.mode == StartMode::LoggedStart) {
    out.distance_m =
        std::hypot(scenario.start.x - scenario.target.x, scenario.start.y - scenario.target.y);
    return {scenario.start, 0.0};
  }
  Spawner sp{world, world.checker().footprint().vehicle(), config, rng, scenario.target};
  if (stage.mode == StartMode::RolloutHeading)
    return {drive_out(sp, stage, /*check_heading=*/true, out), 0.0};

  // SampledHeading: the position comes from the rollout ("lateral offset is taken from the
  // rollout"), the heading is redrawn around the target's until the footprint is free there.
  // A few fresh rollouts are tried before keeping a rollout heading.
  constexpr int kPositionTries = 4;
  Pose fallback_pose = scenario.target;
  bool have_fallback = false;
  for (int position_try = 0; position_try < kPositionTries; ++position_try) {
    SpawnInfo drive_info;
    const Pose position = drive_out(sp, stage, /*check_heading=*/false, drive_info);
    out.attempts += drive_info.attempts;
    out.fallback = drive_info.fallback;
    out.distance_m = drive_info.distance_m;
    const double range = deg_to_rad(stage.max_heading_deg);
    for (int t = 0; t < config.heading_tries; ++t) {
      const Pose pose{position.x, position.y,
                      normalize_angle(scenario.target.heading_rad + rng.uniform(-range, range))};
      if (sp.valid(pose)) return {pose, 0.0};
    }
    if (sp.heading_dev_deg(position) <= stage.max_heading_deg) {
      out.heading_kept = true;
      return {position, 0.0};
    }
    if (!have_fallback) {
      fallback_pose = position;
      have_fallback = true;
    }
  }
  out.heading_kept = true;
  return {fallback_pose, 0.0};
}

}  // namespace parkbench
