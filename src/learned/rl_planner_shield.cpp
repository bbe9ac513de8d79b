// The RlPlanner's safety shield: a greedy chunk that would crash, or lead the greedy policy
// into a crash within the look-ahead, is swapped for the best-scoring safe one
// (learned/safety_shield.hpp does the search).
#include <vector>

#include "decision_state_key.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/rl/masked_categorical.hpp"
#include "parkbench/rl/ppo.hpp"

namespace parkbench {

bool RlPlanner::continuation_crashes(const ParkingEnv& env, LookaheadState s) {
  const rl::NetworkConfig& net = network_->config();
  lookahead_actions_.resize(static_cast<std::size_t>(net.action_heads));
  for (int decision = 0; decision < config_.shield.lookahead; ++decision) {
    env.observe(s, lookahead_observation_);
    network_->act(lookahead_observation_, lookahead_output_);
    if (decision == 0) next_output_ = lookahead_output_;  // the next decision's, if it is taken
    const float* logits = lookahead_output_.logits.data();
    if (env.masks_actions()) {
      // The continuation the masked planner would drive: the best allowed choice per head.
      lookahead_masks_.resize(static_cast<std::size_t>(net.logits_size()));
      choose_masked_chunk(
          env, chunking_, s,
          [&](int head, const std::uint8_t* mask) {
            return rl::greedy_masked_head(logits + head * net.action_choices, mask,
                                          net.action_choices);
          },
          0, lookahead_actions_.data(), lookahead_masks_.data());
    } else {
      rl::greedy_actions(logits, net.action_heads, net.action_choices, lookahead_actions_.data());
    }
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
    if (greedy != Outcome::Running || config_.shield.lookahead == 0) return false;
    if (!continuation_crashes(env, end)) {
      next_output_ready_ = true;
      return false;
    }
  }
  const int count = config_.shield.lookahead == 0 ? 1 : config_.shield.candidates;
  safe_chunks(env, chunking_, logits, heads, net.action_choices, shield_, count, actions.data(),
              candidates_);
  const SafeChunk* pick = nullptr;
  for (const SafeChunk& c : candidates_) {
    if (c.actions == actions) continue;  // the greedy chunk itself failed the look-ahead
    // Loop guard: a state the rollout has already decided in would replay the same decision.
    if (config_.shield.avoid_revisits && visited_.count(detail::state_key(c.end)) != 0) continue;
    if (pick == nullptr) pick = &c;  // the fallback: the best safe chunk
    if (config_.shield.lookahead == 0 || c.ends_episode()) {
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

}  // namespace parkbench
