#pragma once
// The learned planner of the paper (section 3, Figure "method"): the trained policy drives
// ParkingEnv, wrapped in the ActionChunking the policy was trained with, from the logged start
// with greedy actions; the trajectory it leaves is the planned path.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "parkbench/planners/planner.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/policy_network.hpp"

namespace parkbench {

struct RlPlannerConfig {
  std::string policy;     //!< checkpoint or exported policy file (.pbck)
  int max_steps {1000};   //!< give up after this many primitive steps [steps]
  void validate() const;  //!< throws parkbench::Error naming the field
};

class ParkingEnv;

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
  //! From a policy already in memory (a checkpoint or an exported policy).
  RlPlanner(const rl::Checkpoint& policy, int max_steps = 1000);

  std::string name() const override { return "rl"; }
  //! Path: one PathPoint per primitive step (0.08 m apart), starting at the start pose.
  //! Success on reaching the goal; NoPath (message: collision / out of bounds / step limit)
  //! otherwise; StartInCollision; InvalidInput on a non-finite pose; Timeout past the budget.
  PlanResult plan(const Scenario& scenario, const PlanOptions& options) override;

  const rl::NetworkConfig& network_config() const { return network_->config(); }
  const EnvConfig& env_config() const { return env_config_; }
  void set_decision_observer(DecisionObserver observer) { observer_ = std::move(observer); }

private:
  void init(const rl::Checkpoint& policy);

  EnvConfig env_config_;
  ActionChunkingConfig chunking_;
  int max_steps_ {1000};
  std::unique_ptr<rl::PolicyNetwork> network_;
  DecisionObserver observer_;
};

}  // namespace parkbench
