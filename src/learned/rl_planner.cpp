#include "parkbench/learned/rl_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "decision_state_key.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/rl/network_io.hpp"
#include "parkbench/rl/ppo.hpp"
#include "planning_env.hpp"

namespace parkbench {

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
  config_ = config;
  shield_ = config.shield.search;
  goal_shot_ = config.goal_shot.shot;
}

RlPlanner::RlPlanner(const rl::Checkpoint& policy, int max_steps) {
  if (max_steps <= 0)
    throw Error(detail::field_message("RlPlanner", "max_steps", max_steps, "must be > 0"));
  RlPlannerConfig config;
  config.max_steps = max_steps;
  configure(config);
  init(policy);
}

void RlPlanner::init(const rl::Checkpoint& policy) {
  env_config_ = detail::planning_env_config(policy, config_.max_steps, config_.action_mask,
                                            config_.clearance_m, "RlPlannerConfig");
  chunking_ = policy.chunking;
  network_ = std::make_unique<rl::PolicyNetwork>(rl::deserialize_network(policy.network, "policy"));
  if (config_.goal_shot.enabled && !config_.goal_shot.exact) {
    shot_primitives_ = require_shot_primitives(env_config_.actions, "RlPlannerConfig");
  }
  if (config_.goal_shot.enabled) {
    shot_env_config_ = env_config_;
    shot_env_config_.collision.safety_margin_m += config_.goal_shot.margin_m;
  }
  // Without any margin: the evaluation's own checker, even for a policy trained with one.
  loose_env_config_ = env_config_;
  loose_env_config_.collision.safety_margin_m = 0.0;
  loose_shot_env_config_ = loose_env_config_;
  loose_shot_env_config_.collision.safety_margin_m += config_.goal_shot.margin_m;
}

bool RlPlanner::rollout(ActionChunking& env, ParkingEnv& inner, const ParkingEnv& shot_env,
                        const Pose& start, Rng* sampler, const RolloutSummary* bound,
                        const std::function<double()>& elapsed, double time_budget_s,
                        RolloutSummary& summary) {
  const rl::NetworkConfig& net = network_->config();
  const int heads = net.action_heads, choices = net.action_choices;
  std::vector<int> actions(static_cast<std::size_t>(heads));
  std::vector<std::uint8_t> masks(static_cast<std::size_t>(heads * choices));
  std::vector<double> uniforms(static_cast<std::size_t>(heads));
  const bool masked = env.masks_actions();
  rl::SingleOutput out;
  StepResult& r = summary.last;
  ResetOptions reset;
  reset.scenario_index = 0;
  reset.start = start;
  env.reset(0, reset, r);
  summary.interventions = 0;
  next_output_ready_ = false;
  visited_.clear();
  const bool observed = observer_ && sampler == nullptr;
  const bool watch_loops =
      config_.retry.stop_greedy_loops && config_.retry.rollouts > 1 && sampler == nullptr;
  decided_.clear();
  for (int decision = 0; !r.terminated && !r.truncated; ++decision) {
    if (elapsed() > time_budget_s) return false;
    // Pivots and length only grow: past the best success this rollout cannot be chosen.
    if ((bound != nullptr &&
         (r.info.pivots > bound->pivots ||
          (r.info.pivots == bound->pivots && r.info.path_length_m >= bound->length_m))) ||
        (sampler != nullptr && r.info.steps >= config_.retry.max_steps)) {
      summary.pruned = true;
      break;
    }
    if (watch_loops && !decided_.insert(detail::state_key(inner.lookahead_state())).second) {
      summary.looped = true;
      break;
    }
    if (config_.goal_shot.enabled && config_.goal_shot.exact) {
      const LookaheadState& at = inner.lookahead_state();
      const Pose& target = inner.current_world().scenario().target;
      if (std::hypot(at.vehicle.pose.x - target.x, at.vehicle.pose.y - target.y) <=
          goal_shot_.radius_m) {
        summary.curves = exact_goal_shot(at, target, env_config_.vehicle, goal_shot_.max_pivots,
                                         shot_costs_, shot_env.current_world().checker());
        if (summary.curves) {
          summary.shot = true;
          break;
        }
      }
    } else if (config_.goal_shot.enabled &&
               goal_shot(shot_env, inner.lookahead_state(), shot_primitives_, goal_shot_,
                         shot_actions_)) {
      for (const int primitive : shot_actions_) {
        inner.step_unobserved(&primitive, r);
        if (r.terminated || r.truncated) break;
      }
      summary.shot = true;
      break;
    }
    // The look-ahead already ran the network on this state (same observation, bit for bit).
    if (next_output_ready_)
      std::swap(out, next_output_);
    else
      network_->act(r.observation, out);
    next_output_ready_ = false;
    if (observed) observer_(decision, inner, r.observation, out);
    const float* logits = out.logits.data();
    if (sampler == nullptr) {
      if (masked)
        rl::greedy_masked_actions(env, logits, actions.data(), masks.data());
      else
        rl::greedy_actions(logits, heads, choices, actions.data());
    } else {
      tempered_logits_.assign(out.logits.begin(), out.logits.end());
      for (float& z : tempered_logits_) z = static_cast<float>(z / config_.retry.temperature);
      logits = tempered_logits_.data();
      if (masked) {
        for (double& u : uniforms) u = sampler->uniform();
        rl::sample_masked_actions(env, logits, uniforms.data(), actions.data(), masks.data());
      } else {
        rl::sample_actions(logits, heads, choices, *sampler, actions.data());
      }
    }
    if (config_.shield.avoid_revisits) visited_.insert(detail::state_key(inner.lookahead_state()));
    if (config_.shield.enabled && shield(inner, logits, actions)) ++summary.interventions;
    env.step(actions.data(), r);
  }
  summary.goal = !summary.pruned && !summary.looped &&
                 (r.info.outcome == Outcome::Goal || summary.curves.has_value());
  summary.pivots = r.info.pivots;
  summary.length_m = r.info.path_length_m;
  if (summary.curves) {
    summary.pivots += shot_pivots(*summary.curves, inner.lookahead_state().last_direction);
    summary.length_m += summary.curves->total_length;
  }
  return true;
}

PlanResult RlPlanner::plan(const Scenario& scenario, const PlanOptions& options) {
  without_clearance_ = false;
  PlanResult kept = plan_in(scenario, options, env_config_, shot_env_config_);
  const bool fallback = config_.clearance_fallback && env_config_.collision.safety_margin_m > 0.0;
  if (!fallback ||
      (kept.status != PlanStatus::NoPath && kept.status != PlanStatus::StartInCollision))
    return kept;
  // No rollout kept the clearance (or the start lies within it): the same without it, in the
  // time left.
  PlanOptions rest = options;
  rest.time_budget_s = options.time_budget_s - kept.time_s;
  if (!(rest.time_budget_s > 0.0)) return kept;
  PlanResult loose = plan_in(scenario, rest, loose_env_config_, loose_shot_env_config_);
  without_clearance_ = true;
  loose.message = "with the clearance: " + kept.message +
                  (loose.message.empty() ? "; planned without it" : "; without: " + loose.message);
  loose.time_s += kept.time_s;
  return loose;
}

PlanResult RlPlanner::plan_in(const Scenario& scenario, const PlanOptions& options,
                              const EnvConfig& env_config, const EnvConfig& shot_env_config) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const std::function<double()> elapsed = [&] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  PlanResult result;
  shield_interventions_ = 0;
  chosen_rollout_ = 0;
  ended_with_shot_ = false;
  if (const std::string why = invalid_plan_input(scenario, options); !why.empty()) {
    result.status = PlanStatus::InvalidInput;
    result.message = why;
    result.time_s = elapsed();
    return result;
  }
  auto world = std::make_shared<const World>(scenario, env_config);
  if (world->checker().collides(scenario.start)) {
    result.status = PlanStatus::StartInCollision;
    result.message = "the start pose collides with an obstacle";
    result.time_s = elapsed();
    return result;
  }
  auto parking = std::make_unique<ParkingEnv>(WorldSet{world}, env_config);
  ParkingEnv* inner = parking.get();
  inner->set_max_episode_steps(config_.max_steps);
  ActionChunking env(std::move(parking), chunking_);
  // The goal shot simulates in the same env, or in one of the same scene with its margin.
  std::unique_ptr<ParkingEnv> margin_env;
  if (config_.goal_shot.enabled && config_.goal_shot.margin_m > 0.0) {
    margin_env = std::make_unique<ParkingEnv>(
        WorldSet{std::make_shared<const World>(scenario, shot_env_config)}, shot_env_config);
    margin_env->set_max_episode_steps(config_.max_steps);
  }
  const ParkingEnv& shot_env = margin_env ? *margin_env : *inner;

  // The rollout's poses, then the exact shot's curves when it ended with one.
  auto take_path = [&](const std::optional<rs::Path>& curves) {
    result.path.clear();
    int direction = 1;
    for (const TrajectoryPoint& p : inner->trajectory()) {
      if (p.direction != 0) direction = p.direction;
      result.path.push_back({p.state.pose, p.state.steer_rad, direction});
    }
    if (curves) append_exact_shot(result.path, *curves, env_config_.vehicle, shot_costs_);
  };
  RolloutSummary best, current;
  bool found = false, timed_out = false;
  StepResult greedy_end;
  bool greedy_looped = false;
  for (int i = 0; i < config_.retry.rollouts; ++i) {
    const bool greedy_won = found && chosen_rollout_ == 0;
    if ((found && config_.retry.selection == RolloutSelection::FirstSuccess) ||
        (greedy_won && config_.retry.selection == RolloutSelection::BestIfGreedyFails))
      break;
    Rng sampler(static_cast<std::uint64_t>(config_.retry.seed) + static_cast<std::uint64_t>(i));
    current = RolloutSummary{};
    if (!rollout(env, *inner, shot_env, scenario.start, i == 0 ? nullptr : &sampler,
                 found ? &best : nullptr, elapsed, options.time_budget_s, current)) {
      timed_out = true;
      if (i == 0) take_path(std::nullopt);
      break;
    }
    if (i == 0) {
      greedy_end = current.last;
      greedy_looped = current.looped;
    }
    if (current.goal) {
      best = current;
      found = true;
      chosen_rollout_ = i;
      shield_interventions_ = current.interventions;
      ended_with_shot_ = current.shot;
      take_path(current.curves);
    } else if (i == 0) {
      shield_interventions_ = current.interventions;
      take_path(std::nullopt);  // the fallback when no rollout succeeds
    }
  }
  if (found) {
    result.status = PlanStatus::Success;
    if (!ended_with_shot_ && config_.goal_shot.exact && config_.goal_shot.finish_m > 0.0)
      finish_on_target(result.path, scenario.target, config_.goal_shot.finish_m,
                       env_config_.vehicle, goal_shot_.max_pivots, shot_costs_,
                       shot_env.current_world().checker());
  } else if (timed_out) {
    result.status = PlanStatus::Timeout;
    result.message = "time budget exceeded";
  } else {
    const StepResult& r = greedy_end;
    result.status = PlanStatus::NoPath;
    if (greedy_looped) {
      result.message = "policy rollout came back to a state it had decided in (a loop) after " +
                       std::to_string(r.info.steps) + " steps, and no sampled rollout succeeded";
    } else {
      const Outcome end =
          r.truncated && r.info.outcome == Outcome::Running ? Outcome::Truncated : r.info.outcome;
      result.message = std::string("policy episode ended without reaching the goal: ") +
                       to_string(end) + " after " + std::to_string(r.info.steps) + " steps";
    }
  }
  result.time_s = elapsed();
  return result;
}

}  // namespace parkbench
