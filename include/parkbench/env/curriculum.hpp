#pragma once
// Curriculum learning, paper sections 3.2 and 4.1 (Figure "cl") and appendix C: start poses
// spawned by rolling the car out of its target slot with the bicycle model, in 8 stages of
// growing distance and heading perturbation, plus the scheduler that promotes between them.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/core/field_table.hpp"
#include "parkbench/env/parking_env.hpp"

namespace parkbench {

class VectorEnv;

enum class StartMode {
  RolloutHeading,  //!< stages 1-2: pose and heading exactly as the rollout left them
  SampledHeading,  //!< stages 3-7: rollout position, heading resampled around the target's
  LoggedStart,     //!< stage 8: the scenario's logged start pose
  //! Not in the paper: a state of one of the scenario's demonstrations (DemonstrationStates),
  //! with a share of the demonstration left to drive drawn in [min_share, max_share]: a reverse
  //! curriculum along expert paths. Scenarios without a demonstration fall back to
  //! RolloutHeading with the stage's distance and heading fields.
  Demonstration,
};
inline constexpr config::Choice<StartMode> kStartModeNames[] = {
    {"rollout_heading", StartMode::RolloutHeading},
    {"sampled_heading", StartMode::SampledHeading},
    {"logged_start", StartMode::LoggedStart},
    {"demonstration", StartMode::Demonstration}};
const char* to_string(StartMode mode);

//! One curriculum stage. Distances are straight-line rear-axle distances from the target pose;
//! heading deviations are |heading - target heading|.
struct CurriculumStage {
  StartMode mode{StartMode::RolloutHeading};
  double min_distance_m{0.5};    //!< rollout stops once this far from the target... [m]
  double max_distance_m{1.5};    //!< ...and never ends farther than this [m]
  double max_heading_deg{20.0};  //!< heading deviation bound: the sampling range (±) for
                                 //!< SampledHeading, an accept limit for RolloutHeading [deg]
  int max_episode_steps{100};    //!< episode limit in this stage [primitive steps]
  double min_share{0.0};         //!< Demonstration: least share of the demonstration left
  double max_share{1.0};         //!< Demonstration: most share left (1: its start)
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.choice("mode", self.mode, kStartModeNames);
    v.field("min_distance_m", self.min_distance_m);
    v.field("max_distance_m", self.max_distance_m);
    v.field("max_heading_deg", self.max_heading_deg);
    v.field("max_episode_steps", self.max_episode_steps);
    const bool demonstration = self.mode == StartMode::Demonstration;
    v.field("min_share", self.min_share, config::written_if(demonstration));
    v.field("max_share", self.max_share, config::written_if(demonstration));
  }
  void validate(int stage) const;  //!< `stage` (1-based) names it in messages
};

//! The paper's 8 stages (docs/training_envs.md has the table); limits as in appendix C.
std::vector<CurriculumStage> default_curriculum_stages();

//! How RolloutFromTarget drives the car out of the slot.
struct RolloutConfig {
  double step_m{0.08};               //!< displacement per step, one primitive (0.8 m/s * 0.1 s) [m]
  double steer_step_deg{8.0};        //!< steering change per step, as the primitives [deg]
  double min_segment_m{0.4};         //!< piecewise-constant steering: shortest segment [m]
  double max_segment_m{2.5};         //!< longest segment [m]
  double reverse_probability{0.15};  //!< chance that a segment after the first one reverses
  //! An attempt is abandoned after (path_factor * distance + 2 m) / step_m steps.
  double path_factor{4.0};
  double max_rewind_m{2.0};  //!< a blocked step backs up a random stretch up to this [m]
  int max_blocked{20};       //!< blocked steps (collision/out of bounds) per attempt
  int max_attempts{16};      //!< rollout attempts before falling back
  int heading_tries{48};     //!< heading samples per position (SampledHeading)
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("step_m", self.step_m);
    v.field("steer_step_deg", self.steer_step_deg);
    v.field("min_segment_m", self.min_segment_m);
    v.field("max_segment_m", self.max_segment_m);
    v.field("reverse_probability", self.reverse_probability);
    v.field("path_factor", self.path_factor);
    v.field("max_rewind_m", self.max_rewind_m);
    v.field("max_blocked", self.max_blocked);
    v.field("max_attempts", self.max_attempts);
    v.field("heading_tries", self.heading_tries);
  }
  void validate() const;
};

enum class PromotionRule {
  SuccessRate,    //!< window success rate >= threshold, after a minimum number of episodes
  FixedSchedule,  //!< after a fixed number of env steps in each stage
};
inline constexpr config::Choice<PromotionRule> kPromotionRuleNames[] = {
    {"success_rate", PromotionRule::SuccessRate}, {"fixed_schedule", PromotionRule::FixedSchedule}};

struct CurriculumConfig {
  std::vector<CurriculumStage> stages{default_curriculum_stages()};  //!< stage 1 first
  RolloutConfig rollout{};
  PromotionRule rule{PromotionRule::SuccessRate};
  int window_episodes{200};         //!< W, episodes in the success-rate window
  double success_threshold{0.8};    //!< promote when the window's success rate reaches this
  int min_episodes_per_stage{200};  //!< and at least this many episodes were run in the stage
  //! SuccessRate: also promote once a stage has run this many env steps, whatever its success
  //! (0 = no cap). Bounds the time spent on spawns the policy plateaus on [primitive steps].
  std::int64_t max_stage_env_steps{0};
  //! FixedSchedule: env steps to spend in stage s (entry s-1), one entry per stage but the last
  //! (which runs until training stops) [primitive steps].
  std::vector<std::int64_t> stage_env_steps{};
  //! Share of episodes that start as in an earlier stage (uniformly chosen), against forgetting.
  //! They count towards the success window like any other episode.
  double replay_fraction{0.1};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.list("stages", self.stages);
    v.object("rollout", self.rollout);
    v.choice("rule", self.rule, kPromotionRuleNames);
    v.field("window_episodes", self.window_episodes);
    v.field("success_threshold", self.success_threshold);
    v.field("min_episodes_per_stage", self.min_episodes_per_stage);
    v.field("max_stage_env_steps", self.max_stage_env_steps);
    v.field("stage_env_steps", self.stage_env_steps);
    v.field("replay_fraction", self.replay_fraction);
  }
  void validate() const;
};

//! Diagnostics of one spawn (for tests and statistics).
struct SpawnInfo {
  int attempts{0};           //!< rollout attempts used
  bool fallback{false};      //!< no attempt hit the distance range: closest valid pose used
  bool heading_kept{false};  //!< SampledHeading found no free heading: rollout heading kept
  double distance_m{0.0};    //!< achieved rear-axle distance from the target [m]
};

//! RolloutFromTarget of Algorithm 1: starts at the target with zero steering and drives out with
//! piecewise-constant random steering (first segment forward: the slot is entered in reverse),
//! checking every step against the world's collision checker and bounds; blocked steps are not
//! taken and start a new segment. Stops once the distance reaches one drawn in the stage range.
//! The result is collision-free and in bounds by construction, with zero steering.
//! LoggedStart returns the scenario's start. Never throws; uses only `rng` for randomness.
VehicleState rollout_from_target(const World& world, const CurriculumStage& stage,
                                 const RolloutConfig& config, Rng& rng, SpawnInfo* info = nullptr);

//! For StartMode::Demonstration: per scenario (index into the env's WorldSet), the state
//! sequences of its demonstrations, each from its start to the state before the goal step.
using DemonstrationStates = std::vector<std::vector<std::vector<VehicleState>>>;

//! A Demonstration-mode start: a demonstration of `scenario_index` drawn uniformly, then a state
//! on it with share s ~ U[stage.min_share, stage.max_share] of its steps left to drive. Falls
//! back to rollout_from_target (as RolloutHeading) when `demos` has none for the scenario.
VehicleState demonstration_start(const World& world, int scenario_index,
                                 const CurriculumStage& stage, const RolloutConfig& config,
                                 const DemonstrationStates* demos, Rng& rng);

//! A StartSampler (for ParkingEnv::set_start_sampler) spawning as stage `stage` (1-based),
//! with the config's replay fraction; `demos` serves Demonstration stages. Stateless: safe to
//! share between envs and threads.
StartSampler make_start_sampler(const CurriculumConfig& config, int stage,
                                std::shared_ptr<const DemonstrationStates> demos = nullptr);

//! Sets env's start sampler and max_episode_steps for `stage` (1-based). The sampler acts from
//! the next reset on, the step limit at once.
void apply_curriculum_stage(ParkingEnv& env, const CurriculumConfig& config, int stage,
                            std::shared_ptr<const DemonstrationStates> demos = nullptr);

//! The ParkingEnv inside `env` (itself, or under ActionChunking wrappers), or nullptr.
ParkingEnv* find_parking_env(Environment& env);

//! A promotion, for logging: message() = "curriculum: stage 3 -> 4 at 1.2M steps (success 0.83
//! over 200)".
struct PromotionEvent {
  int from_stage{1};
  int to_stage{2};
  std::int64_t env_steps{0};
  double success_rate{0.0};  //!< window success rate (SuccessRate rule)
  int window{0};             //!< episodes in the window
  std::string message() const;
};

//! Checkpointable state of a scheduler.
struct CurriculumState {
  int stage{1};                           //!< 1-based
  std::int64_t stage_start_env_steps{0};  //!< env step count when the stage began
  std::int64_t episodes_in_stage{0};
  std::vector<std::uint8_t> window{};  //!< recent outcomes (1 = success), oldest first
};

//! Holds the current stage and decides promotions. Not thread-safe: call it from the learner's
//! thread, between vector-env steps.
class CurriculumScheduler {
public:
  explicit CurriculumScheduler(CurriculumConfig config = {});

  int stage() const { return stage_; }  //!< 1-based, 1 .. num_stages()
  int num_stages() const { return static_cast<int>(config_.stages.size()); }
  const CurriculumStage& current() const {
    return config_.stages[static_cast<std::size_t>(stage_ - 1)];
  }
  const CurriculumConfig& config() const { return config_; }

  void record_episode(bool success);
  //! Success rate over the window (0 if empty) and the episodes in it.
  double success_rate() const;
  int window_size() const { return count_; }
  std::int64_t episodes_in_stage() const { return episodes_in_stage_; }

  //! Promotes by one stage if the rule says so; `env_steps` is the total so far. Calls the
  //! promotion callback (if any) and returns true on promotion. Never past the last stage.
  bool maybe_promote(std::int64_t env_steps);
  void set_promotion_callback(std::function<void(const PromotionEvent&)> callback) {
    on_promote_ = std::move(callback);
  }

  //! Applies the current stage to every ParkingEnv of `envs` (found through wrappers);
  //! throws parkbench::Error if some env has none.
  void apply(VectorEnv& envs) const;
  void apply(ParkingEnv& env) const { apply_curriculum_stage(env, config_, stage_, demos_); }
  //! The demonstrations Demonstration stages spawn on (from the next apply() on).
  void set_demonstrations(std::shared_ptr<const DemonstrationStates> demos) {
    demos_ = std::move(demos);
  }

  CurriculumState state() const;
  //! Throws parkbench::Error on a state that does not fit this config.
  void restore(const CurriculumState& state);

private:
  void clear_window();

  CurriculumConfig config_;
  int stage_{1};
  std::int64_t stage_start_env_steps_{0};
  std::int64_t episodes_in_stage_{0};
  std::vector<std::uint8_t> ring_;  // window_episodes slots
  int head_{0};                     // next slot to write
  int count_{0};
  int successes_{0};
  std::function<void(const PromotionEvent&)> on_promote_;
  std::shared_ptr<const DemonstrationStates> demos_;
};

}  // namespace parkbench
