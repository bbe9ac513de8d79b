#pragma once
// The curriculum's settings, paper sections 3.2 and 4.1 and appendix C: the 8 stages of growing
// distance and heading perturbation, how a stage's starts are rolled out of the target slot,
// and when the scheduler (env/curriculum.hpp) promotes. Plain data with field tables.
#include <cstdint>
#include <string>
#include <vector>

#include "parkbench/core/field_table.hpp"

namespace parkbench {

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

}  // namespace parkbench
