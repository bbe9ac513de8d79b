#pragma once
// The learned planner of the paper (section 3, Figure "method"): the trained policy drives
// ParkingEnv, wrapped in the ActionChunking the policy was trained with, from the logged start
// with greedy actions; the trajectory it leaves is the planned path. Optionally a safety shield
// (not in the paper) simulates each chunk first and swaps one that would crash, or lead into a
// crash within the look-ahead, for the most probable one that does not. Optionally (not in the
// paper either) it runs several rollouts, the greedy one and some sampled from the policy, and
// keeps the successful one with the fewest pivots.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "parkbench/learned/goal_shot.hpp"
#include "parkbench/core/field_table.hpp"
#include "parkbench/planners/planner.hpp"
#include "parkbench/learned/safety_shield.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/policy_network.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/action_chunking.hpp"

namespace parkbench {

//! Which of several rollouts a plan keeps (RlPlannerConfig::rollouts).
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

struct RlPlannerConfig {
  std::string policy;     //!< checkpoint or exported policy file (.pbck)
  int max_steps {1000};   //!< give up after this many primitive steps [steps]
  //! Safety shield (not in the paper; learned/safety_shield.hpp): a greedy chunk that would
  //! crash is replaced by the best-scoring one that does not. Off: the paper's planner.
  bool shield {false};
  double shield_pivot_penalty {0.0};  //!< score cost of a direction change in a chunk (>= 0)
  int shield_max_nodes {4096};        //!< search nodes per intervention; then the greedy runs
  //! Look-ahead: a chunk also counts as crashing when the greedy policy, continued from where it
  //! leaves the car, crashes within this many decisions (0: only the chunk itself).
  int shield_lookahead {0};
  //! With look-ahead: safe chunks tried, best first; when none passes, the best safe one runs.
  int shield_candidates {8};
  //! Loop guard: with look-ahead, a replacement chunk must not end in a state (2 cm, 0.5 deg,
  //! 1 deg of steering, motion sign) where the rollout already made a decision; the greedy
  //! policy would repeat itself there.
  bool shield_avoid_revisits {false};
  //! Several rollouts: rollout 0 is the greedy one; rollout i > 0 samples every head from the
  //! policy's softmax at `sample_temperature` (logits / T) with Rng(sample_seed + i). Which
  //! one the plan is: `rollout_selection`; when none succeeds, the greedy rollout's.
  int rollouts {1};
  //! Goal shot (learned/goal_shot.hpp): before each decision within goal_shot_radius_m of the
  //! target, a collision-free Reeds-Shepp path to the goal, driven with the primitives, ends
  //! the rollout. Needs forward/reverse primitives that keep the steering and standstill
  //! steering primitives in the action set.
  bool goal_shot {false};
  double goal_shot_radius_m {12.0};
  int goal_shot_candidates {8};
  int goal_shot_steer_levels {1};  //!< GoalShotConfig::steer_levels
  int goal_shot_max_pivots {1};    //!< GoalShotConfig::max_pivots
  //! The shot is simulated with the footprint grown by this much more than the env's [m]: a
  //! Reeds-Shepp path at full lock hugs the obstacles, and the planner may see them inexactly.
  double goal_shot_margin_m {0.0};
  double sample_temperature {1.0};  //!< > 0; below 1 sharpens the policy towards greedy
  int sample_seed {0};  //!< >= 0
  //! A sampled rollout gives up after this many primitive steps (a wandering one would
  //! otherwise run to max_steps and cost as much as five plans).
  int sample_max_steps {500};
  RolloutSelection rollout_selection {RolloutSelection::BestOfAll};
  //! With rollouts > 1: the greedy rollout ends as failed when it comes back to a decision state
  //! (the loop guard's grid) it has already decided in. The deterministic policy would circle
  //! there until the step limit; the sampled rollouts get the time instead.
  bool stop_greedy_loops {false};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("policy", self.policy);
    v.field("max_steps", self.max_steps);
    v.field("shield", self.shield);
    v.field("shield_pivot_penalty", self.shield_pivot_penalty);
    v.field("shield_max_nodes", self.shield_max_nodes);
    v.field("shield_lookahead", self.shield_lookahead);
    v.field("shield_candidates", self.shield_candidates);
    v.field("shield_avoid_revisits", self.shield_avoid_revisits);
    v.field("rollouts", self.rollouts);
    v.field("sample_temperature", self.sample_temperature);
    v.field("sample_seed", self.sample_seed);
    v.field("sample_max_steps", self.sample_max_steps);
    v.choice("rollout_selection", self.rollout_selection, kRolloutSelectionNames);
    v.field("stop_greedy_loops", self.stop_greedy_loops);
    v.field("goal_shot", self.goal_shot);
    v.field("goal_shot_radius_m", self.goal_shot_radius_m);
    v.field("goal_shot_candidates", self.goal_shot_candidates);
    v.field("goal_shot_steer_levels", self.goal_shot_steer_levels);
    v.field("goal_shot_max_pivots", self.goal_shot_max_pivots);
    v.field("goal_shot_margin_m", self.goal_shot_margin_m);
  }
  GoalShotConfig goal_shot_config() const;  //!< the goal_shot_* fields
  void validate() const;  //!< throws parkbench::Error naming the field
  //! "greedy": the paper's planner (the defaults); "shielded": the shield with a one-decision
  //! look-ahead and the loop guard; "shielded_shot": the shield (crash check only) and the goal
  //! shot; "retry": "shielded_shot", and where it fails up to 7 more rollouts sampled at
  //! temperature 0.5 until one succeeds (docs/results.md, "Test-time aids"). `policy` stays
  //! empty.
  static RlPlannerConfig preset(const std::string& name);
  static std::vector<std::string> preset_names();
};

//! Sees every decision of a plan() rollout before it is executed: its index (0 = at the start),
//! the env (pose, observed point indices), the observation and the network's output (logits,
//! value, attention weights). For inspection tools; costs nothing when not set. With several
//! rollouts it sees the greedy one (rollout 0) only.
using DecisionObserver = std::function<void(int decision, const ParkingEnv& env,
                                            const Observation& observation,
                                            const rl::SingleOutput& output)>;

class RlPlanner final : public Planner {
public:
  //! Loads `config.policy`; throws parkbench::Error naming the file on a bad or missing file.
  explicit RlPlanner(const RlPlannerConfig& config);
  //! From a policy already in memory (a checkpoint or an exported policy); `config.policy` is
  //! ignored.
  RlPlanner(const rl::Checkpoint& policy, const RlPlannerConfig& config);
  RlPlanner(const rl::Checkpoint& policy, int max_steps = 1000);

  std::string name() const override { return "rl"; }
  //! Path: one PathPoint per primitive step (0.08 m apart), starting at the start pose.
  //! Success on reaching the goal; NoPath (message: collision / out of bounds / step limit)
  //! otherwise; StartInCollision; InvalidInput on a non-finite pose; Timeout past the budget.
  PlanResult plan(const Scenario& scenario, const PlanOptions& options) override;

  const rl::NetworkConfig& network_config() const { return network_->config(); }
  const EnvConfig& env_config() const { return env_config_; }
  //! Decisions of the last plan()'s chosen rollout whose chunk the shield replaced.
  int shield_interventions() const { return shield_interventions_; }
  //! Which rollout the last plan() returned (0: the greedy one).
  int chosen_rollout() const { return chosen_rollout_; }
  //! Whether the last plan()'s chosen rollout ended with a goal shot.
  bool ended_with_shot() const { return ended_with_shot_; }
  void set_decision_observer(DecisionObserver observer) { observer_ = std::move(observer); }

private:
  //! What one rollout left: its outcome, length, pivots and shield interventions.
  struct RolloutSummary {
    StepResult last;
    bool goal {false};
    bool pruned {false};  // stopped early: it could no longer beat the best success
    int pivots {0};
    double length_m {0.0};
    int interventions {0};
    bool shot {false};  // it ended with a goal shot
    bool looped {false};  // stop_greedy_loops ended it
  };
  //! Runs one rollout of `env` (wrapping `inner`) from `start`; greedy when `sampler` is null;
  //! goal shots are simulated in `shot_env`. `bound`, when set, is the best success so far: the
  //! rollout stops once its pivots and length cannot beat it. False when the time budget ran
  //! out.
  bool rollout(ActionChunking& env, ParkingEnv& inner, const ParkingEnv& shot_env,
               const Pose& start, Rng* sampler, const RolloutSummary* bound,
               const std::function<double()>& elapsed, double time_budget_s,
               RolloutSummary& summary);
  void configure(const RlPlannerConfig& config);  // config_ and what derives from it
  void init(const rl::Checkpoint& policy);
  //! Whether the greedy policy, from `s`, crashes within shield_lookahead_ decisions.
  bool continuation_crashes(const ParkingEnv& env, LookaheadState s);
  //! The shield (with look-ahead); true when it replaced `actions`.
  bool shield(const ParkingEnv& env, const float* logits, std::vector<int>& actions);

  RlPlannerConfig config_;  // validated; `policy` is not used after construction
  EnvConfig env_config_;
  ActionChunkingConfig chunking_;
  ShieldConfig shield_;       // from config_
  GoalShotConfig goal_shot_;  // from config_
  // Scratch for the look-ahead.
  Observation lookahead_observation_;
  rl::SingleOutput lookahead_output_;
  std::vector<int> lookahead_actions_;
  std::vector<SafeChunk> candidates_;
  // The look-ahead's network output at the state the executed chunk leads to, reused there.
  rl::SingleOutput next_output_;
  bool next_output_ready_ {false};
  std::unordered_set<std::uint64_t> visited_;
  std::unique_ptr<rl::PolicyNetwork> network_;
  DecisionObserver observer_;
  std::unordered_set<std::uint64_t> decided_;  // the greedy rollout's decision states
  std::vector<float> tempered_logits_;
  ShotPrimitives shot_primitives_;
  std::vector<int> shot_actions_;
  EnvConfig shot_env_config_;  // env_config_ with the shot's margin
  bool ended_with_shot_ {false};
  int shield_interventions_ {0};
  int chosen_rollout_ {0};
};

}  // namespace parkbench
