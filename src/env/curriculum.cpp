// Curriculum configuration, stage application and the promotion scheduler (paper section 4.1).
// The spawning itself (RolloutFromTarget) lives in curriculum_rollout.cpp.
#include "parkbench/env/curriculum.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/detail/format_steps.hpp"
#include "parkbench/env/vector_env.hpp"

namespace parkbench {
namespace {
using ::parkbench::detail::require;
}  // namespace

const char* to_string(StartMode mode) { return config::name_of(mode, kStartModeNames); }

std::vector<CurriculumStage> default_curriculum_stages() {
  // Distances grow so that each stage overlaps the previous one; heading ranges grow to ±100 deg,
  // which covers the logged starts' typical misalignment with the slot. Step limits: appendix C.
  using M = StartMode;
  return {
      {M::RolloutHeading, 0.5, 1.5, 20.0, 100},   {M::RolloutHeading, 1.0, 3.0, 40.0, 200},
      {M::SampledHeading, 2.0, 4.0, 15.0, 400},   {M::SampledHeading, 3.0, 6.0, 30.0, 400},
      {M::SampledHeading, 4.0, 8.0, 50.0, 800},   {M::SampledHeading, 6.0, 10.0, 75.0, 800},
      {M::SampledHeading, 8.0, 14.0, 100.0, 800}, {M::LoggedStart, 0.0, 0.0, 0.0, 1000},
  };
}

void CurriculumStage::validate(int stage) const {
  const std::string owner = "CurriculumConfig.stages[" + std::to_string(stage - 1) + "]";
  require(config::is_named(mode, kStartModeNames), owner, "mode", static_cast<int>(mode),
          "must be one of " + config::names_list(kStartModeNames));
  require(std::isfinite(min_share) && min_share >= 0.0 && min_share <= 1.0, owner, "min_share",
          min_share, "must be in [0, 1]");
  require(std::isfinite(max_share) && max_share >= min_share && max_share <= 1.0, owner,
          "max_share", max_share, "must be in [min_share, 1]");
  require(max_episode_steps > 0, owner, "max_episode_steps", max_episode_steps, "must be > 0");
  if (mode == StartMode::LoggedStart) return;
  require(std::isfinite(min_distance_m) && min_distance_m > 0.0, owner, "min_distance_m",
          min_distance_m, "must be finite and > 0");
  require(std::isfinite(max_distance_m) && max_distance_m >= min_distance_m, owner,
          "max_distance_m", max_distance_m, "must be finite and >= min_distance_m");
  require(std::isfinite(max_heading_deg) && max_heading_deg >= 0.0 && max_heading_deg <= 180.0,
          owner, "max_heading_deg", max_heading_deg, "must be in [0, 180]");
}

void RolloutConfig::validate() const {
  const std::string owner = "RolloutConfig";
  require(std::isfinite(step_m) && step_m > 0.0 && step_m <= 1.0, owner, "step_m", step_m,
          "must be in (0, 1]");
  require(std::isfinite(steer_step_deg) && steer_step_deg > 0.0, owner, "steer_step_deg",
          steer_step_deg, "must be finite and > 0");
  require(std::isfinite(min_segment_m) && min_segment_m > 0.0, owner, "min_segment_m",
          min_segment_m, "must be finite and > 0");
  require(std::isfinite(max_segment_m) && max_segment_m >= min_segment_m, owner, "max_segment_m",
          max_segment_m, "must be finite and >= min_segment_m");
  require(reverse_probability >= 0.0 && reverse_probability <= 1.0, owner, "reverse_probability",
          reverse_probability, "must be in [0, 1]");
  require(std::isfinite(path_factor) && path_factor >= 1.0, owner, "path_factor", path_factor,
          "must be finite and >= 1");
  require(std::isfinite(max_rewind_m) && max_rewind_m > 0.0, owner, "max_rewind_m", max_rewind_m,
          "must be finite and > 0");
  require(max_blocked >= 0, owner, "max_blocked", max_blocked, "must be >= 0");
  require(max_attempts >= 1, owner, "max_attempts", max_attempts, "must be >= 1");
  require(heading_tries >= 1, owner, "heading_tries", heading_tries, "must be >= 1");
}

void CurriculumConfig::validate() const {
  const std::string owner = "CurriculumConfig";
  require(!stages.empty(), owner, "stages", stages.size(), "needs at least one stage");
  for (std::size_t s = 0; s < stages.size(); ++s) stages[s].validate(static_cast<int>(s) + 1);
  rollout.validate();
  require(window_episodes >= 1, owner, "window_episodes", window_episodes, "must be >= 1");
  require(success_threshold >= 0.0 && success_threshold <= 1.0, owner, "success_threshold",
          success_threshold, "must be in [0, 1]");
  require(min_episodes_per_stage >= 0, owner, "min_episodes_per_stage", min_episodes_per_stage,
          "must be >= 0");
  require(max_stage_env_steps >= 0, owner, "max_stage_env_steps", max_stage_env_steps,
          "must be >= 0 (0: no cap)");
  require(replay_fraction >= 0.0 && replay_fraction <= 1.0, owner, "replay_fraction",
          replay_fraction, "must be in [0, 1]");
  if (rule == PromotionRule::FixedSchedule) {
    require(stage_env_steps.size() + 1 == stages.size(), owner, "stage_env_steps.size()",
            stage_env_steps.size(), "FixedSchedule needs one entry per stage but the last");
    for (std::size_t s = 0; s < stage_env_steps.size(); ++s)
      require(stage_env_steps[s] > 0, owner, ("stage_env_steps[" + std::to_string(s) + "]").c_str(),
              stage_env_steps[s], "must be > 0");
  } else {
    require(rule == PromotionRule::SuccessRate, owner, "rule", static_cast<int>(rule),
            "unknown promotion rule");
  }
}

VehicleState demonstration_start(const World& world, int scenario_index,
                                 const CurriculumStage& stage, const RolloutConfig& config,
                                 const DemonstrationStates* demos, Rng& rng) {
  if (!demos || scenario_index < 0 || scenario_index >= static_cast<int>(demos->size()) ||
      (*demos)[static_cast<std::size_t>(scenario_index)].empty()) {
    CurriculumStage fallback = stage;
    fallback.mode = StartMode::RolloutHeading;
    return rollout_from_target(world, fallback, config, rng);
  }
  const auto& list = (*demos)[static_cast<std::size_t>(scenario_index)];
  const auto& states = list[static_cast<std::size_t>(rng.below(list.size()))];
  const double share = rng.uniform(stage.min_share, stage.max_share);
  // share 1 is the start (index 0); share 0 the last state before the goal step.
  const auto last = static_cast<double>(states.size() - 1);
  const auto index = static_cast<std::size_t>(std::lround((1.0 - share) * last));
  return states[std::min(index, states.size() - 1)];
}

StartSampler make_start_sampler(const CurriculumConfig& config, int stage,
                                std::shared_ptr<const DemonstrationStates> demos) {
  config.validate();
  require(stage >= 1 && stage <= static_cast<int>(config.stages.size()), "make_start_sampler",
          "stage", stage, "out of range");
  const std::size_t index = static_cast<std::size_t>(stage - 1);
  return [stages = config.stages, rollout = config.rollout, replay = config.replay_fraction, index,
          demos = std::move(demos)](const World& world, int scenario_index, Rng& rng) {
    std::size_t s = index;
    if (s > 0 && replay > 0.0 && rng.uniform() < replay) s = static_cast<std::size_t>(rng.below(s));
    if (stages[s].mode == StartMode::Demonstration)
      return demonstration_start(world, scenario_index, stages[s], rollout, demos.get(), rng);
    return rollout_from_target(world, stages[s], rollout, rng);
  };
}

void apply_curriculum_stage(ParkingEnv& env, const CurriculumConfig& config, int stage,
                            std::shared_ptr<const DemonstrationStates> demos) {
  env.set_start_sampler(make_start_sampler(config, stage, std::move(demos)));
  env.set_max_episode_steps(config.stages[static_cast<std::size_t>(stage - 1)].max_episode_steps);
}

ParkingEnv* find_parking_env(Environment& env) {
  if (auto* parking = dynamic_cast<ParkingEnv*>(&env)) return parking;
  if (auto* chunking = dynamic_cast<ActionChunking*>(&env))
    return find_parking_env(chunking->inner());
  return nullptr;
}

ParkingEnv& parking_env_at(VectorEnv& envs, int i, const std::string& caller) {
  ParkingEnv* env = find_parking_env(envs.env(i));
  if (!env)
    throw Error(caller + ": env " + std::to_string(i) +
                " is neither a ParkingEnv nor a wrapper around one");
  return *env;
}

std::string PromotionEvent::message() const {
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.2f", success_rate);
  return "curriculum: stage " + std::to_string(from_stage) + " -> " + std::to_string(to_stage) +
         " at " + detail::format_steps(env_steps) + " steps (success " + rate + " over " +
         std::to_string(window) + ")";
}

CurriculumScheduler::CurriculumScheduler(CurriculumConfig config) : config_(std::move(config)) {
  config_.validate();
  ring_.assign(static_cast<std::size_t>(config_.window_episodes), 0);
}

void CurriculumScheduler::clear_window() {
  std::fill(ring_.begin(), ring_.end(), 0);
  head_ = count_ = successes_ = 0;
}

void CurriculumScheduler::record_episode(bool success) {
  const int w = config_.window_episodes;
  if (count_ == w)
    successes_ -= ring_[static_cast<std::size_t>(head_)];
  else
    ++count_;
  ring_[static_cast<std::size_t>(head_)] = success ? 1 : 0;
  successes_ += success ? 1 : 0;
  head_ = (head_ + 1) % w;
  ++episodes_in_stage_;
}

double CurriculumScheduler::success_rate() const {
  return count_ == 0 ? 0.0 : static_cast<double>(successes_) / count_;
}

bool CurriculumScheduler::maybe_promote(std::int64_t env_steps) {
  if (stage_ >= num_stages()) return false;
  bool promote = false;
  if (config_.rule == PromotionRule::SuccessRate) {
    promote = (episodes_in_stage_ >= config_.min_episodes_per_stage &&
               count_ >= config_.window_episodes && success_rate() >= config_.success_threshold) ||
              (config_.max_stage_env_steps > 0 &&
               env_steps - stage_start_env_steps_ >= config_.max_stage_env_steps);
  } else {
    promote = env_steps - stage_start_env_steps_ >=
              config_.stage_env_steps[static_cast<std::size_t>(stage_ - 1)];
  }
  if (!promote) return false;
  const PromotionEvent event{stage_, stage_ + 1, env_steps, success_rate(), count_};
  ++stage_;
  stage_start_env_steps_ = env_steps;
  episodes_in_stage_ = 0;
  clear_window();
  if (on_promote_) on_promote_(event);
  return true;
}

void CurriculumScheduler::apply(VectorEnv& envs) const {
  for (int i = 0; i < envs.num_envs(); ++i)
    apply(parking_env_at(envs, i, "CurriculumScheduler::apply"));
}

CurriculumState CurriculumScheduler::state() const {
  CurriculumState s;
  s.stage = stage_;
  s.stage_start_env_steps = stage_start_env_steps_;
  s.episodes_in_stage = episodes_in_stage_;
  const int w = config_.window_episodes;
  s.window.reserve(static_cast<std::size_t>(count_));
  for (int k = 0; k < count_; ++k)
    s.window.push_back(ring_[static_cast<std::size_t>((head_ - count_ + k + w) % w)]);
  return s;
}

void CurriculumScheduler::restore(const CurriculumState& s) {
  const std::string owner = "CurriculumState";
  require(s.stage >= 1 && s.stage <= num_stages(), owner, "stage", s.stage,
          "out of range for this curriculum");
  require(s.stage_start_env_steps >= 0, owner, "stage_start_env_steps", s.stage_start_env_steps,
          "must be >= 0");
  require(s.episodes_in_stage >= 0, owner, "episodes_in_stage", s.episodes_in_stage,
          "must be >= 0");
  require(s.window.size() <= static_cast<std::size_t>(config_.window_episodes), owner,
          "window.size()", s.window.size(), "exceeds window_episodes");
  stage_ = s.stage;
  stage_start_env_steps_ = s.stage_start_env_steps;
  episodes_in_stage_ = s.episodes_in_stage;
  clear_window();
  // Replaying through record_episode rebuilds the ring in order; restore the counter after.
  for (std::uint8_t outcome : s.window) record_episode(outcome != 0);
  episodes_in_stage_ = s.episodes_in_stage;
}

}  // namespace parkbench
