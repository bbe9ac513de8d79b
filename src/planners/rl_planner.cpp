#include "parkbench/planners/rl_planner.hpp"

#include <chrono>
#include <vector>

#include "parkbench/env.hpp"
#include "parkbench/error.hpp"
#include "parkbench/rl/network_io.hpp"
#include "parkbench/rl/ppo.hpp"
#include "parkbench/wrappers/action_chunking.hpp"

namespace parkbench {

void RlPlannerConfig::validate() const {
  if (policy.empty())
    throw Error("RlPlannerConfig.policy is empty: give the policy file (\"policy\": PATH)");
  if (max_steps <= 0)
    throw Error(detail::field_message("RlPlannerConfig", "max_steps", max_steps, "must be > 0"));
}

RlPlanner::RlPlanner(const RlPlannerConfig& config) : max_steps_(config.max_steps) {
  config.validate();
  init(rl::load_checkpoint(config.policy));
}

RlPlanner::RlPlanner(const rl::Checkpoint& policy, int max_steps) : max_steps_(max_steps) {
  if (max_steps <= 0)
    throw Error(detail::field_message("RlPlanner", "max_steps", max_steps, "must be > 0"));
  init(policy);
}

void RlPlanner::init(const rl::Checkpoint& policy) {
  env_config_ = policy.env;
  env_config_.max_episode_steps = max_steps_;
  chunking_ = policy.chunking;
  network_ = std::make_unique<rl::PolicyNetwork>(rl::deserialize_network(policy.network, "policy"));
}

PlanResult RlPlanner::plan(const Scenario& scenario, const PlanOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  PlanResult result;
  if (!is_finite(scenario.start) || !is_finite(scenario.target)) {
    result.status = PlanStatus::InvalidInput;
    result.message = "start or target pose is not finite";
    result.time_s = elapsed();
    return result;
  }
  auto world = std::make_shared<const World>(scenario, env_config_);
  if (world->checker().collides(scenario.start)) {
    result.status = PlanStatus::StartInCollision;
    result.message = "the start pose collides with an obstacle";
    result.time_s = elapsed();
    return result;
  }
  auto parking = std::make_unique<ParkingEnv>(WorldSet {world}, env_config_);
  ParkingEnv* inner = parking.get();
  inner->set_max_episode_steps(max_steps_);
  ActionChunking env(std::move(parking), chunking_);

  const rl::NetworkConfig& net = network_->config();
  std::vector<int> actions(static_cast<std::size_t>(net.action_heads));
  rl::SingleOutput out;
  StepResult r;
  ResetOptions reset;
  reset.scenario_index = 0;
  reset.start = scenario.start;
  env.reset(0, reset, r);
  for (int decision = 0; !r.terminated && !r.truncated; ++decision) {
    if (elapsed() > options.time_budget_s) {
      result.status = PlanStatus::Timeout;
      result.message = "time budget exceeded";
      break;
    }
    network_->act(r.observation, out);
    if (observer_) observer_(decision, *inner, r.observation, out);
    rl::greedy_actions(out.logits.data(), net.action_heads, net.action_choices, actions.data());
    env.step(actions.data(), r);
  }
  int direction = 1;
  for (const TrajectoryPoint& p : inner->trajectory()) {
    if (p.direction != 0) direction = p.direction;
    result.path.push_back({p.state.pose, p.state.steer_rad, direction});
  }
  if (result.status != PlanStatus::Timeout) {
    if (r.info.outcome == Outcome::Goal) {
      result.status = PlanStatus::Success;
    } else {
      result.status = PlanStatus::NoPath;
      result.message = std::string("policy episode ended without reaching the goal: ") +
                       to_string(r.truncated && r.info.outcome == Outcome::Running
                                     ? Outcome::Truncated
                                     : r.info.outcome) +
                       " after " + std::to_string(r.info.steps) + " steps";
    }
  }
  result.time_s = elapsed();
  return result;
}

}  // namespace parkbench
