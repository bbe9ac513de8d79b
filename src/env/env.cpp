// ParkingEnv: the closed-loop simulator of paper sections 3.1-3.4 with the Eq. (2) reward.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "parkbench/core/error.hpp"
#include "parkbench/env/parking_env.hpp"

namespace parkbench {
namespace {

constexpr int kEgoDim = 6;  // without the action mask features

float clip_unit(double v) { return static_cast<float>(std::clamp(v, -1.0, 1.0)); }

}  // namespace

ParkingEnv::ParkingEnv(WorldSet worlds, const EnvConfig& config)
    : worlds_(std::move(worlds)), config_(config), max_episode_steps_(config.max_episode_steps) {
  config_.validate();
  for (std::size_t j = 0; j < kNumPrimitives; ++j)
    stands_still_ = stands_still_ || config_.actions.control(j).ds_m == 0.0;
  if (worlds_.empty()) throw Error("ParkingEnv: the world set is empty");
  for (std::size_t i = 0; i < worlds_.size(); ++i)
    if (!worlds_[i]) throw Error("ParkingEnv: worlds[" + std::to_string(i) + "] is null");
  // A usable episode before the first reset(): scenario 0 from its logged start, so that a
  // step() without reset() is defined (Gymnasium would raise; our step() never throws).
  state_.pose = worlds_[0]->scenario().start;
  state_.pose.heading_rad = normalize_angle(state_.pose.heading_rad);
  trajectory_.reserve(static_cast<std::size_t>(max_episode_steps_) + 1);
  trajectory_.push_back({state_, 0});
  observed_.reserve(static_cast<std::size_t>(config_.observation.max_points));
}

ObservationSpace ParkingEnv::observation_space() const {
  ObservationSpace space;
  space.ego_dim =
      kEgoDim + (config_.observation.action_mask_features ? static_cast<int>(kNumPrimitives) : 0);
  space.max_points = config_.observation.max_points;
  space.point_dim = 2;
  space.low = -1.0f;
  space.high = 1.0f;
  return space;
}

void ParkingEnv::set_start_sampler(StartSampler sampler) { sampler_ = std::move(sampler); }

void ParkingEnv::set_scenario_chooser(ScenarioChooser chooser) { chooser_ = std::move(chooser); }

void ParkingEnv::set_scenario_step_limits(std::vector<int> limits) {
  if (!limits.empty() && limits.size() != worlds_.size())
    throw Error(detail::field_message(
        "ParkingEnv", "scenario_step_limits.size()", limits.size(),
        "must be 0 or the number of worlds (" + std::to_string(worlds_.size()) + ")"));
  for (std::size_t i = 0; i < limits.size(); ++i)
    if (limits[i] < 1)
      throw Error(detail::field_message("ParkingEnv",
                                        ("scenario_step_limits[" + std::to_string(i) + "]").c_str(),
                                        limits[i], "must be >= 1"));
  step_limits_ = std::move(limits);
}

void ParkingEnv::set_max_episode_steps(int steps) {
  if (steps < 1)
    throw Error(detail::field_message("ParkingEnv", "max_episode_steps", steps, "must be >= 1"));
  max_episode_steps_ = steps;
  trajectory_.reserve(static_cast<std::size_t>(steps) + 1);
}

const World& ParkingEnv::current_world() const {
  return *worlds_[static_cast<std::size_t>(scenario_index_)];
}

void ParkingEnv::reset(std::optional<std::uint64_t> seed, const ResetOptions& options,
                       StepResult& out) {
  if (seed) rng_.reseed(*seed);
  const int num_worlds = static_cast<int>(worlds_.size());
  int index = 0;
  if (options.scenario_index) {
    index = *options.scenario_index;
    if (index < 0 || index >= num_worlds)
      throw Error(detail::field_message("ResetOptions", "scenario_index", index,
                                        "must be in [0, " + std::to_string(num_worlds) + ")"));
  } else if (chooser_) {
    index = chooser_(rng_);
    if (index < 0 || index >= num_worlds)
      throw Error(detail::field_message("ParkingEnv", "scenario chooser result", index,
                                        "must be in [0, " + std::to_string(num_worlds) + ")"));
  } else {
    index = static_cast<int>(rng_.below(static_cast<std::uint64_t>(num_worlds)));
  }
  if (!step_limits_.empty()) max_episode_steps_ = step_limits_[static_cast<std::size_t>(index)];
  const World& world = *worlds_[static_cast<std::size_t>(index)];

  VehicleState start;
  if (options.start) {
    start.pose = *options.start;
    if (!is_finite(start.pose))
      throw Error("ResetOptions.start = (" + std::to_string(start.pose.x) + ", " +
                  std::to_string(start.pose.y) + ", " + std::to_string(start.pose.heading_rad) +
                  "): must be finite");
  } else if (sampler_) {
    // The sampler's steering is used unless the options override it.
    start = sampler_(world, index, rng_);
    if (!is_finite(start.pose) || !std::isfinite(start.steer_rad))
      throw Error("ParkingEnv: the start sampler returned a non-finite state for scenario " +
                  std::to_string(index) + " ('" + world.scenario().name + "')");
  } else {
    start.pose = world.scenario().start;
  }
  if (options.start_steer_rad) start.steer_rad = *options.start_steer_rad;
  if (!std::isfinite(start.steer_rad) ||
      std::abs(start.steer_rad) > config_.vehicle.max_steer_rad + 1e-12)
    throw Error(detail::field_message("ResetOptions", "start_steer_rad", start.steer_rad,
                                      "must be finite and within +-max_steer_rad"));
  start.pose.heading_rad = normalize_angle(start.pose.heading_rad);

  scenario_index_ = index;
  state_ = start;
  last_direction_ = 0;
  steps_ = 0;
  pivots_ = 0;
  path_length_m_ = 0.0;
  trajectory_.clear();
  trajectory_.reserve(static_cast<std::size_t>(max_episode_steps_) + 1);
  trajectory_.push_back({state_, 0});
  observed_.reserve(static_cast<std::size_t>(config_.observation.max_points));
  last_terminated_ = false;
  last_truncated_ = false;
  mask_known_ = false;
  dead_start_ = !has_allowed_primitive(*this, lookahead_state(), config_.action_mask);

  const ObservationSpace space = observation_space();
  out.observation.ego.assign(static_cast<std::size_t>(space.ego_dim), 0.0f);
  out.observation.points.assign(static_cast<std::size_t>(space.max_points * space.point_dim), 0.0f);
  out.observation.mask.assign(static_cast<std::size_t>(space.max_points), 0.0f);
  observe(out.observation);

  last_reward_ = 0.0;
  last_info_ = StepInfo{};
  last_info_.scenario_index = scenario_index_;
  const Pose& target = world.scenario().target;
  const Point2 centre = geometric_center(state_.pose, config_.vehicle);
  const Point2 goal = geometric_center(target, config_.vehicle);
  last_info_.position_error_m = std::hypot(centre.x - goal.x, centre.y - goal.y);
  last_info_.heading_error_rad = std::abs(angle_diff(state_.pose.heading_rad, target.heading_rad));
  out.reward = 0.0;
  out.terminated = false;
  out.truncated = false;
  out.info = last_info_;
}

Outcome ParkingEnv::terminal_outcome(const VehicleState& s, double& position_error_m,
                                     double& heading_error_rad) const noexcept {
  const World& world = current_world();
  const Scenario& scenario = world.scenario();
  const Point2 centre = geometric_center(s.pose, config_.vehicle);
  const Point2 goal = geometric_center(scenario.target, config_.vehicle);
  position_error_m = std::hypot(centre.x - goal.x, centre.y - goal.y);
  heading_error_rad = std::abs(angle_diff(s.pose.heading_rad, scenario.target.heading_rad));
  if (world.checker().collides(s.pose)) return Outcome::Collision;
  if (!world.bounds().contains({s.pose.x, s.pose.y})) return Outcome::OutOfBounds;
  if (position_error_m <= config_.goal_position_tol_m &&
      heading_error_rad <= config_.goal_heading_tol_rad)
    return Outcome::Goal;
  return Outcome::Running;
}

LookaheadStep ParkingEnv::simulate(LookaheadState& s, int primitive) const noexcept {
  LookaheadStep step;
  if (last_terminated_ || last_truncated_) {
    step.outcome = last_info_.outcome;
    return step;
  }
  const int index = std::clamp(primitive, 0, static_cast<int>(kNumPrimitives) - 1);
  const Control control = config_.actions.control(static_cast<std::size_t>(index));
  s.vehicle = bicycle_step(s.vehicle, control, config_.vehicle);
  ++s.steps;
  const int direction = motion_sign(control.ds_m);
  step.direction_change = direction != 0 && s.last_direction != 0 && direction != s.last_direction;
  if (direction != 0) s.last_direction = direction;
  double position_error_m = 0.0;
  double heading_error_rad = 0.0;
  step.outcome = terminal_outcome(s.vehicle, position_error_m, heading_error_rad);
  if (step.outcome == Outcome::Running && s.steps >= max_episode_steps_)
    step.outcome = Outcome::Truncated;
  return step;
}

void ParkingEnv::advance(const int* action, StepResult& out, bool observe_always) noexcept {
  if (last_terminated_ || last_truncated_) {
    // After the episode ended: a no-op replaying the terminal result until reset().
    observe(out.observation);
    out.reward = last_reward_;
    out.terminated = last_terminated_;
    out.truncated = last_truncated_;
    out.info = last_info_;
    return;
  }
  const RewardConfig& r = config_.reward;
  const bool masked = config_.action_mask != ActionMaskKind::Off;
  if (masked && dead_start_) {
    stuck(out);  // a start from which every primitive is masked
    return;
  }
  const int index = std::clamp(action ? *action : 0, 0, static_cast<int>(kNumPrimitives) - 1);
  const Control control = config_.actions.control(static_cast<std::size_t>(index));

  const VehicleState previous = state_;
  state_ = bicycle_step(previous, control, config_.vehicle);  // Eq. (1)
  const int direction = motion_sign(control.ds_m);
  ++steps_;
  path_length_m_ += std::abs(control.ds_m);

  // Eq. (2): the terminal events are exclusive; the shaping terms add to whichever applies.
  StepInfo info;
  double reward = r.time;
  info.outcome = terminal_outcome(state_, info.position_error_m, info.heading_error_rad);
  mask_known_ = false;
  // No way on is needed where the episode ends anyway (terminal event or step limit). With a
  // primitive that stands still (ds = 0 leaves x, y and the normalised heading bit for bit) a
  // running state always has one, as its own pose was just found free and in bounds.
  if (masked && !stands_still_ && info.outcome == Outcome::Running && steps_ < max_episode_steps_ &&
      !has_allowed_primitive(*this, {state_, direction != 0 ? direction : last_direction_, steps_},
                             config_.action_mask))
    info.outcome = Outcome::Stuck;
  const bool terminated = info.outcome != Outcome::Running;
  // Stuck is charged as a collision: every way on from there is one.
  if (info.outcome == Outcome::Collision || info.outcome == Outcome::Stuck) reward += r.collision;
  if (info.outcome == Outcome::OutOfBounds) reward += r.out_of_bounds;
  if (info.outcome == Outcome::Goal) reward += r.goal;
  if (direction != 0 && last_direction_ != 0 && direction != last_direction_) {
    info.direction_change = true;
    reward += r.direction_change;
    ++pivots_;
  }
  if (direction != 0) last_direction_ = direction;
  info.idle = state_.pose.x == previous.pose.x && state_.pose.y == previous.pose.y &&
              state_.pose.heading_rad == previous.pose.heading_rad &&
              state_.steer_rad == previous.steer_rad;
  if (info.idle) reward += r.idle;
  if (r.charge_remaining_time &&
      (info.outcome == Outcome::Collision || info.outcome == Outcome::OutOfBounds ||
       info.outcome == Outcome::Stuck))
    reward += r.time * std::max(0, max_episode_steps_ - steps_);
  const bool truncated = !terminated && steps_ >= max_episode_steps_;
  if (truncated) info.outcome = Outcome::Truncated;

  // Capacity max_episode_steps + 1 was reserved, and an episode never outgrows it.
  trajectory_.push_back({state_, direction});
  finish_step(info, reward, terminated, truncated, observe_always || terminated || truncated, out);
}

void ParkingEnv::stuck(StepResult& out) noexcept {
  // No primitive is executed: the car stays, and the episode ends.
  const RewardConfig& r = config_.reward;
  ++steps_;
  trajectory_.push_back({state_, 0});
  StepInfo info;
  info.outcome = terminal_outcome(state_, info.position_error_m, info.heading_error_rad);
  info.outcome = Outcome::Stuck;
  info.idle = true;
  double reward = r.time + r.collision;
  if (r.charge_remaining_time) reward += r.time * std::max(0, max_episode_steps_ - steps_);
  finish_step(info, reward, true, false, true, out);
}

void ParkingEnv::finish_step(StepInfo& info, double reward, bool terminated, bool truncated,
                             bool observe_now, StepResult& out) noexcept {
  info.steps = steps_;
  info.primitive_steps = 1;
  info.path_length_m = path_length_m_;
  info.pivots = pivots_;
  info.scenario_index = scenario_index_;
  if (observe_now) observe(out.observation);
  out.reward = reward;
  out.terminated = terminated;
  out.truncated = truncated;
  out.info = info;
  last_reward_ = reward;
  last_terminated_ = terminated;
  last_truncated_ = truncated;
  last_info_ = info;
}

PrimitiveMask ParkingEnv::current_mask() const {
  if (!mask_known_) {
    const bool ended = last_terminated_ || last_truncated_;
    mask_ = ended && masks_actions()
                ? 0
                : allowed_primitives(*this, lookahead_state(), config_.action_mask);
    mask_known_ = true;
  }
  return mask_;
}

void ParkingEnv::observe(Observation& out) const {
  observe(lookahead_state(),
          config_.observation.action_mask_features ? current_mask() : kAllPrimitives, out);
}

int ParkingEnv::action_mask(const int* /*prefix*/, int head, std::uint8_t* out) const {
  // One head: a later one is never executed.
  const PrimitiveMask mask = head == 0 ? current_mask() : 0;
  for (int j = 0; j < static_cast<int>(kNumPrimitives); ++j) out[j] = allows(mask, j) ? 1 : 0;
  return count_allowed(mask);
}

void ParkingEnv::observe(const LookaheadState& state, Observation& out) const {
  observe(state,
          config_.observation.action_mask_features
              ? allowed_primitives(*this, state, config_.action_mask)
              : kAllPrimitives,
          out);
}

// Ego-centric observation (section 3.2): everything in the rear-axle frame, divided by the
// sensing range and clipped to [-1, 1]; with action_mask_features the mask's bits follow.
void ParkingEnv::observe(const LookaheadState& state, PrimitiveMask mask, Observation& out) const {
  const ObservationConfig& oc = config_.observation;
  const World& world = current_world();
  const Scenario& scenario = world.scenario();
  const Pose& ego = state.vehicle.pose;
  const double inv_range = 1.0 / oc.sensing_range_m;
  const double c = std::cos(ego.heading_rad), s = std::sin(ego.heading_rad);

  const bool mask_features = oc.action_mask_features;
  out.ego.resize(kEgoDim + (mask_features ? kNumPrimitives : 0));
  const double tdx = scenario.target.x - ego.x, tdy = scenario.target.y - ego.y;
  const double dtheta = scenario.target.heading_rad - ego.heading_rad;
  out.ego[0] = clip_unit((c * tdx + s * tdy) * inv_range);
  out.ego[1] = clip_unit((-s * tdx + c * tdy) * inv_range);
  out.ego[2] = static_cast<float>(std::cos(dtheta));
  out.ego[3] = static_cast<float>(std::sin(dtheta));
  out.ego[4] = clip_unit(state.vehicle.steer_rad / config_.vehicle.max_steer_rad);
  out.ego[5] = static_cast<float>(state.last_direction);
  if (mask_features)
    for (int j = 0; j < static_cast<int>(kNumPrimitives); ++j)
      out.ego[static_cast<std::size_t>(kEgoDim + j)] = allows(mask, j) ? 1.0f : 0.0f;

  const auto n = static_cast<std::size_t>(oc.max_points);
  out.points.resize(2 * n);
  out.mask.resize(n);
  if (oc.selection == PointSelection::Sectors)
    world.sector_points({ego.x, ego.y}, geometric_center(ego, config_.vehicle), ego.heading_rad,
                        oc.sensing_range_m, oc.max_points, observed_);
  else
    world.nearest_points({ego.x, ego.y}, oc.sensing_range_m, oc.max_points, observed_);
  const std::vector<Point2>& pts = scenario.obstacle_points;
  std::size_t k = 0;
  for (; k < observed_.size(); ++k) {
    const Point2& p = pts[static_cast<std::size_t>(observed_[k])];
    const double dx = p.x - ego.x, dy = p.y - ego.y;
    out.points[2 * k] = clip_unit((c * dx + s * dy) * inv_range);
    out.points[2 * k + 1] = clip_unit((-s * dx + c * dy) * inv_range);
    out.mask[k] = 1.0f;
  }
  for (; k < n; ++k) {
    out.points[2 * k] = 0.0f;
    out.points[2 * k + 1] = 0.0f;
    out.mask[k] = 0.0f;
  }
}

}  // namespace parkbench
