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
#include <optional>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/learned/goal_shot.hpp"
#include "parkbench/learned/rl_planner_config.hpp"
#include "parkbench/learned/safety_shield.hpp"
#include "parkbench/planners/planner.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/policy_network.hpp"

namespace parkbench {

//! Sees every decision of a plan() rollout before it is executed: its index (0 = at the start),
//! the env (pose, observed point indices), the observation and the network's output (logits,
//! value, attention weights). For inspection tools; costs nothing when not set. With several
//! rollouts it sees the greedy one (rollout 0) only.
using DecisionObserver =
    std::function<void(int decision, const ParkingEnv& env, const Observation& observation,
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
  //! Whether the last plan() planned without the clearance (RlPlannerConfig::clearance_fallback).
  bool without_clearance() const { return without_clearance_; }
  void set_decision_observer(DecisionObserver observer) { observer_ = std::move(observer); }

private:
  //! What one rollout left: its outcome, length, pivots and shield interventions.
  struct RolloutSummary {
    StepResult last;
    bool goal{false};
    bool pruned{false};  // stopped early: it could no longer beat the best success
    int pivots{0};
    double length_m{0.0};
    int interventions{0};
    bool shot{false};                // it ended with a goal shot
    bool looped{false};              // stop_greedy_loops ended it
    std::optional<rs::Path> curves;  // the exact shot it ended with
  };
  //! Runs one rollout of `env` (wrapping `inner`) from `start`; greedy when `sampler` is null;
  //! goal shots are simulated in `shot_env`. `bound`, when set, is the best success so far: the
  //! rollout stops once its pivots and length cannot beat it. False when the time budget ran
  //! out.
  bool rollout(ActionChunking& env, ParkingEnv& inner, const ParkingEnv& shot_env,
               const Pose& start, Rng* sampler, const RolloutSummary* bound,
               const std::function<double()>& elapsed, double time_budget_s,
               RolloutSummary& summary);
  //! One plan in `env_config` (the clearance's or the loose one), its goal shot in
  //! `shot_env_config`.
  PlanResult plan_in(const Scenario& scenario, const PlanOptions& options,
                     const EnvConfig& env_config, const EnvConfig& shot_env_config);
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
  std::vector<std::uint8_t> lookahead_masks_;
  std::vector<SafeChunk> candidates_;
  // The look-ahead's network output at the state the executed chunk leads to, reused there.
  rl::SingleOutput next_output_;
  bool next_output_ready_{false};
  std::unordered_set<std::uint64_t> visited_;
  std::unique_ptr<rl::PolicyNetwork> network_;
  DecisionObserver observer_;
  std::unordered_set<std::uint64_t> decided_;  // the greedy rollout's decision states
  std::vector<float> tempered_logits_;
  ShotPrimitives shot_primitives_;
  HybridAStarConfig shot_costs_;  // the exact shot's path costs and spacing: Hybrid A*'s defaults
  std::vector<int> shot_actions_;
  EnvConfig shot_env_config_;  // env_config_ with the shot's margin
  // The two without any collision margin (the evaluation's checker), for clearance_fallback.
  EnvConfig loose_env_config_, loose_shot_env_config_;
  bool without_clearance_{false};
  bool ended_with_shot_{false};
  int shield_interventions_{0};
  int chosen_rollout_{0};
};

}  // namespace parkbench
