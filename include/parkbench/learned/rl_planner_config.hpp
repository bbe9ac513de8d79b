#pragma once
// The RL planner's settings: the policy, and one section per test-time aid (none of them in the
// paper): the safety shield, the goal shot and the sampled retries. JSON form (docs/configs.md):
//   {"policy": "p.pbck", "shield": {"enabled": true, "lookahead": 1}, "goal_shot": {...},
//    "retry": {"rollouts": 8, "temperature": 0.5}}
// Presets are data: rl_planner_config.cpp lists each as the JSON it applies to the defaults.
#include <string>
#include <vector>

#include "parkbench/core/field_table.hpp"
#include "parkbench/env/action_mask.hpp"
#include "parkbench/learned/goal_shot.hpp"
#include "parkbench/learned/safety_shield.hpp"

namespace parkbench {

//! The safety shield (learned/safety_shield.hpp): a greedy chunk that would crash is replaced by
//! the best-scoring one that does not. Off: the paper's planner.
struct RlShieldConfig {
  bool enabled{false};
  ShieldConfig search{};  //!< the search for a safe chunk (pivot penalty, node budget)
  //! Look-ahead: a chunk also counts as crashing when the greedy policy, continued from where it
  //! leaves the car, crashes within this many decisions (0: only the chunk itself).
  int lookahead{0};
  //! With look-ahead: safe chunks tried, best first; when none passes, the best safe one runs.
  int candidates{8};
  //! Loop guard: with look-ahead, a replacement chunk must not end in a state (2 cm, 0.5 deg,
  //! 1 deg of steering, motion sign) where the rollout already made a decision; the greedy
  //! policy would repeat itself there.
  bool avoid_revisits{false};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("enabled", self.enabled);
    ShieldConfig::fields(self.search, v);  // its keys sit beside ours: "pivot_penalty", ...
    v.field("lookahead", self.lookahead);
    v.field("candidates", self.candidates);
    v.field("avoid_revisits", self.avoid_revisits);
  }
  void validate() const;  //!< throws parkbench::Error naming the field
};

//! The goal shot (learned/goal_shot.hpp): before each decision within the shot's radius of the
//! target, a collision-free Reeds-Shepp path to the goal, driven with the primitives, ends the
//! rollout. Needs forward/reverse primitives that keep the steering and standstill steering
//! primitives in the action set.
struct RlGoalShotConfig {
  bool enabled{false};
  GoalShotConfig shot{};  //!< radius, candidates, steering levels, pivots
  //! The shot is simulated with the footprint grown by this much more than the env's [m]: a
  //! Reeds-Shepp path at full lock hugs the obstacles, and the planner may see them inexactly.
  double margin_m{0.0};
  //! true: Hybrid A*'s exact shot (exact_goal_shot, as rl_search's exact_shot): the Reeds-Shepp
  //! paths at full lock within shot.max_pivots, cheapest first by Hybrid A*'s path cost, checked
  //! pose by pose; the path ends on those curves, on the target exactly, and needs no shot
  //! primitives. false: the shot driven with the primitives.
  bool exact{false};
  //! With `exact`: where the rollout reaches the goal tolerance by itself, off the target, its
  //! last finish_m of path are driven again on the exact shot from the latest of its poses that
  //! has one, so that the path ends on the target and not at the tolerance's edge, where a
  //! tracker's centimetres fall outside (docs/trajectory.md). 0: the path is kept as driven [m].
  double finish_m{0.0};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("enabled", self.enabled);
    GoalShotConfig::fields(self.shot, v);  // "radius_m", "candidates", ... beside "enabled"
    v.field("margin_m", self.margin_m);
    v.field("exact", self.exact);
    v.field("finish_m", self.finish_m);
  }
  void validate() const;
};

//! Which of several rollouts a plan keeps (RetryConfig::rollouts).
enum class RolloutSelection {
  //! Every rollout runs; the successful one with the fewest pivots, then the shortest, then the
  //! earliest.
  BestOfAll,
  //! The sampled rollouts run only when the greedy one fails; then the best of them as above.
  //! Costs nothing where the greedy rollout succeeds.
  BestIfGreedyFails,
  //! Rollouts run in order until one succeeds.
  FirstSuccess,
};
inline constexpr config::Choice<RolloutSelection> kRolloutSelectionNames[] = {
    {"best_of_all", RolloutSelection::BestOfAll},
    {"best_if_greedy_fails", RolloutSelection::BestIfGreedyFails},
    {"first_success", RolloutSelection::FirstSuccess}};

//! Several rollouts: rollout 0 is the greedy one; rollout i > 0 samples every head from the
//! policy's softmax at `temperature` (logits / T) with Rng(seed + i). Which one the plan is:
//! `selection`; when none succeeds, the greedy rollout's.
struct RetryConfig {
  int rollouts{1};
  double temperature{1.0};  //!< > 0; below 1 sharpens the policy towards greedy
  int seed{0};              //!< >= 0
  //! A sampled rollout gives up after this many primitive steps (a wandering one would
  //! otherwise run to max_steps and cost as much as five plans).
  int max_steps{500};
  RolloutSelection selection{RolloutSelection::BestOfAll};
  //! With rollouts > 1: the greedy rollout ends as failed when it comes back to a decision state
  //! (the loop guard's grid) it has already decided in. The deterministic policy would circle
  //! there until the step limit; the sampled rollouts get the time instead.
  bool stop_greedy_loops{false};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("rollouts", self.rollouts);
    v.field("temperature", self.temperature);
    v.field("seed", self.seed);
    v.field("max_steps", self.max_steps);
    v.choice("selection", self.selection, kRolloutSelectionNames);
    v.field("stop_greedy_loops", self.stop_greedy_loops);
  }
  void validate() const;
};

struct RlPlannerConfig {
  std::string policy;   //!< checkpoint or exported policy file (.pbck)
  int max_steps{1000};  //!< give up after this many primitive steps [steps]
  //! The action mask the policy acts under (env/action_mask.hpp), whatever it was trained with:
  //! each head takes its best allowed primitive in the state the earlier heads reach. "off": the
  //! paper's planner, which may drive into an obstacle.
  ActionMaskKind action_mask{ActionMaskKind::Exact};
  //! Clearance the rollout keeps from every obstacle [m], added to the policy's collision
  //! margin: under the mask no primitive comes closer, so a tracker that stays within this of
  //! the plan drives it without contact (docs/trajectory.md). 0: the policy's own env.
  double clearance_m{0.0};
  //! Where no rollout keeps the planning margin, clearance_m plus the policy's own collision
  //! margin (or the start lies within it), plan again without any in the time left, so that the
  //! planner parks wherever it parks under the evaluation's checker.
  bool clearance_fallback{false};
  RlShieldConfig shield{};
  RlGoalShotConfig goal_shot{};
  RetryConfig retry{};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("policy", self.policy);
    v.field("max_steps", self.max_steps);
    v.choice("action_mask", self.action_mask, kActionMaskNames);
    v.field("clearance_m", self.clearance_m);
    v.field("clearance_fallback", self.clearance_fallback);
    v.object("shield", self.shield);
    v.object("goal_shot", self.goal_shot);
    v.object("retry", self.retry);
  }
  void validate() const;  //!< throws parkbench::Error naming the field
  //! "greedy": the policy's masked greedy actions (the defaults); "unmasked": the paper's
  //! planner, greedy without the mask; "shielded": the shield with a one-decision
  //! look-ahead and the loop guard; "shielded_shot": the shield (crash check only) and the goal
  //! shot; "retry": "shielded_shot", and where it fails up to 7 more rollouts sampled at
  //! temperature 0.5 until one succeeds (docs/results.md, "Test-time aids"); "clearance": masked
  //! greedy 3 cm clear of every obstacle, ending with the exact goal shot (finish_m 3), and
  //! without the clearance where no plan keeps it, for tracking (docs/trajectory.md). The shield
  //! presets run unmasked, as they were measured. `policy` stays empty.
  static RlPlannerConfig preset(const std::string& name);
  static std::vector<std::string> preset_names();
};

}  // namespace parkbench
