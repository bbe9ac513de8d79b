#pragma once
// The learned planner of the paper (section 3, Figure "method"): the trained policy drives
// ParkingEnv, wrapped in the ActionChunking the policy was trained with, from the logged start
// with greedy actions; the trajectory it leaves is the planned path. Optionally a safety shield
// (not in the paper) simulates each chunk first and swaps one that would crash, or lead into a
// crash within the look-ahead, for the most probable one that does not.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "parkbench/planners/planner.hpp"
#include "parkbench/planners/safety_shield.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/policy_network.hpp"

namespace parkbench {

struct RlPlannerConfig {
  std::string policy;     //!< checkpoint or exported policy file (.pbck)
  int max_steps {1000};   //!< give up after this many primitive steps [steps]
  //! Safety shield (not in the paper; planners/safety_shield.hpp): a greedy chunk that would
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
  void validate() const;  //!< throws parkbench::Error naming the field
  //! "greedy": the paper's planner (the defaults); "shielded": the shield with a one-decision
  //! look-ahead and the loop guard (docs/results.md, "Safety shield"). `policy` stays empty.
  static RlPlannerConfig preset(const std::string& name);
  static std::vector<std::string> preset_names();
};

//! Sees every decision of a plan() rollout before it is executed: its index (0 = at the start),
//! the env (pose, observed point indices), the observation and the network's output (logits,
//! value, attention weights). For inspection tools; costs nothing when not set.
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
  //! Decisions of the last plan() whose chunk the shield replaced.
  int shield_interventions() const { return shield_interventions_; }
  void set_decision_observer(DecisionObserver observer) { observer_ = std::move(observer); }

private:
  void configure(const RlPlannerConfig& config);  // the fields below, from a validated config
  void init(const rl::Checkpoint& policy);
  //! Whether the greedy policy, from `s`, crashes within shield_lookahead_ decisions.
  bool continuation_crashes(const ParkingEnv& env, LookaheadState s);
  //! The shield (with look-ahead); true when it replaced `actions`.
  bool shield(const ParkingEnv& env, const float* logits, std::vector<int>& actions);

  EnvConfig env_config_;
  ActionChunkingConfig chunking_;
  int max_steps_ {1000};
  bool shield_enabled_ {false};
  ShieldConfig shield_;
  int shield_lookahead_ {0};
  int shield_candidates_ {8};
  bool shield_avoid_revisits_ {false};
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
  int shield_interventions_ {0};
};

}  // namespace parkbench
