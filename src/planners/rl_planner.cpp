#include "parkbench/planners/rl_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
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
  if (!(std::isfinite(shield_pivot_penalty) && shield_pivot_penalty >= 0.0))
    throw Error(detail::field_message("RlPlannerConfig", "shield_pivot_penalty",
                                      shield_pivot_penalty, "must be finite and >= 0"));
  if (shield_lookahead < 0)
    throw Error(detail::field_message("RlPlannerConfig", "shield_lookahead", shield_lookahead,
                                      "must be >= 0"));
  if (shield_candidates < 1)
    throw Error(detail::field_message("RlPlannerConfig", "shield_candidates", shield_candidates,
                                      "must be >= 1"));
  if (shield_max_nodes < 1)
    throw Error(detail::field_message("RlPlannerConfig", "shield_max_nodes", shield_max_nodes,
                                      "must be >= 1"));
}

std::vector<std::string> RlPlannerConfig::preset_names() { return {"greedy", "shielded"}; }

RlPlannerConfig RlPlannerConfig::preset(const std::string& name) {
  RlPlannerConfig c;
  if (name == "greedy") return c;
  if (name == "shielded") {
    c.shield = true;
    c.shield_lookahead = 1;
    c.shield_avoid_revisits = true;
    return c;
  }
  throw Error("RlPlannerConfig: unknown preset '" + name + "' (known: greedy, shielded)");
}

RlPlanner::RlPlanner(const RlPlannerConfig& config) {
  config.validate();
  configure(config);
  init(rl::load_checkpoint(config.policy));
}

RlPlanner::RlPlanner(const rl::Checkpoint& policy, const RlPlannerConfig& config) {
  RlPlannerConfig checked = config;
  if (checked.policy.empty()) checked.policy = "(in memory)";
  checked.validate();
  configure(config);
  init(policy);
}

void RlPlanner::configure(const RlPlannerConfig& config) {
  max_steps_ = config.max_steps;
  shield_enabled_ = config.shield;
  shield_ = {config.shield_pivot_penalty, config.shield_max_nodes};
  shield_lookahead_ = config.shield_lookahead;
  shield_candidates_ = config.shield_candidates;
  shield_avoid_revisits_ = config.shield_avoid_revisits;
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

namespace {
// A decision state on a 2 cm / 0.5 deg / 1 deg-of-steering grid, with the last motion sign
// (16 bits per coordinate: the grid wraps every 1.3 km, far beyond any scene).
std::uint64_t state_key(const LookaheadState& s) {
  auto cell = [](double v, double size) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / size)) & 0xFFFF);
  };
  const VehicleState& v = s.vehicle;
  return cell(v.pose.x, 0.02) | cell(v.pose.y, 0.02) << 16 |
         cell(v.pose.heading_rad, deg_to_rad(0.5)) << 32 |
         (cell(v.steer_rad, deg_to_rad(1.0)) & 0xFF) << 48 |
         static_cast<std::uint64_t>(s.last_direction + 1) << 56;
}
}  // namespace

bool RlPlanner::continuation_crashes(const ParkingEnv& env, LookaheadState s) {
  const rl::NetworkConfig& net = network_->config();
  lookahead_actions_.resize(static_cast<std::size_t>(net.action_heads));
  for (int decision = 0; decision < shield_lookahead_; ++decision) {
    env.observe(s, lookahead_observation_);
    network_->act(lookahead_observation_, lookahead_output_);
    if (decision == 0) next_output_ = lookahead_output_;  // the next decision's, if it is taken
    rl::greedy_actions(lookahead_output_.logits.data(), net.action_heads, net.action_choices,
                       lookahead_actions_.data());
    const LookaheadState from = s;
    const Outcome outcome =
        simulate_chunk(env, chunking_, from, lookahead_actions_.data(), net.action_heads, s);
    if (outcome != Outcome::Running) return is_crash(outcome);
  }
  return false;
}

bool RlPlanner::shield(const ParkingEnv& env, const float* logits, std::vector<int>& actions) {
  const rl::NetworkConfig& net = network_->config();
  const int heads = net.action_heads;
  LookaheadState end;
  const Outcome greedy =
      simulate_chunk(env, chunking_, env.lookahead_state(), actions.data(), heads, end);
  next_output_ready_ = false;
  if (!is_crash(greedy)) {
    if (greedy != Outcome::Running || shield_lookahead_ == 0) return false;
    if (!continuation_crashes(env, end)) {
      next_output_ready_ = true;
      return false;
    }
  }
  const int count = shield_lookahead_ == 0 ? 1 : shield_candidates_;
  safe_chunks(env, chunking_, logits, heads, net.action_choices, shield_, count, actions.data(),
              candidates_);
  const SafeChunk* pick = nullptr;
  for (const SafeChunk& c : candidates_) {
    if (c.actions == actions) continue;  // the greedy chunk itself failed the look-ahead
    // Loop guard: a state the rollout has already decided in would replay the same decision.
    if (shield_avoid_revisits_ && visited_.count(state_key(c.end)) != 0) continue;
    if (pick == nullptr) pick = &c;  // the fallback: the best safe chunk
    if (shield_lookahead_ == 0 || c.ends_episode) {
      pick = &c;
      break;
    }
    if (!continuation_crashes(env, c.end)) {
      pick = &c;
      next_output_ready_ = true;
      break;
    }
  }
  if (pick == nullptr) return false;
  actions = pick->actions;
  return true;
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
  shield_interventions_ = 0;
  next_output_ready_ = false;
  visited_.clear();
  for (int decision = 0; !r.terminated && !r.truncated; ++decision) {
    if (elapsed() > options.time_budget_s) {
      result.status = PlanStatus::Timeout;
      result.message = "time budget exceeded";
      break;
    }
    // The look-ahead already ran the network on this state (same observation, bit for bit).
    if (next_output_ready_)
      std::swap(out, next_output_);
    else
      network_->act(r.observation, out);
    next_output_ready_ = false;
    if (observer_) observer_(decision, *inner, r.observation, out);
    rl::greedy_actions(out.logits.data(), net.action_heads, net.action_choices, actions.data());
    if (shield_avoid_revisits_) visited_.insert(state_key(inner->lookahead_state()));
    if (shield_enabled_ && shield(*inner, out.logits.data(), actions)) ++shield_interventions_;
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
