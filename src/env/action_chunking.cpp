#include "parkbench/env/action_chunking.hpp"

#include <string>

#include "parkbench/core/error.hpp"

namespace parkbench {

const char* to_string(ChunkMode mode) { return config::name_of(mode, kChunkModeNames); }

void ActionChunkingConfig::validate() const {
  // An upper limit keeps a typo (400 instead of 4) from silently producing a huge action head.
  if (horizon < 1 || horizon > 64)
    throw Error(
        detail::field_message("ActionChunkingConfig", "horizon", horizon, "must be in [1, 64]"));
  if (mode != ChunkMode::Sequence && mode != ChunkMode::Repeat)
    throw Error(detail::field_message("ActionChunkingConfig", "mode", static_cast<int>(mode),
                                      "must be Sequence or Repeat"));
}

ActionChunking::ActionChunking(std::unique_ptr<Environment> inner,
                               const ActionChunkingConfig& config)
    : inner_(std::move(inner)), config_(config) {
  if (!inner_) throw Error("ActionChunking: the wrapped environment is null");
  config_.validate();
  inner_space_ = inner_->action_space();
  parking_ = dynamic_cast<const ParkingEnv*>(inner_.get());
  if (inner_space_.heads < 1 || inner_space_.choices < 1)
    throw Error("ActionChunking: the wrapped environment's action space {heads = " +
                std::to_string(inner_space_.heads) +
                ", choices = " + std::to_string(inner_space_.choices) + "} is empty");
}

ActionSpace ActionChunking::action_space() const {
  if (config_.mode == ChunkMode::Repeat) return inner_space_;
  return {config_.horizon * inner_space_.heads, inner_space_.choices};
}

void ActionChunking::reset(std::optional<std::uint64_t> seed, const ResetOptions& options,
                           StepResult& out) {
  inner_->reset(seed, options, out);
}

void ActionChunking::step(const int* action, StepResult& out) {
  // Sequence mode advances through the action array one inner action per sub-step; Repeat mode
  // re-reads the same one.
  const int stride = config_.mode == ChunkMode::Sequence ? inner_space_.heads : 0;
  double total_reward = 0.0;
  bool any_direction_change = false;
  bool any_idle = false;
  int executed = 0;
  for (int k = 0; k < config_.horizon; ++k) {
    // Only the last sub-step's observation is returned: the others need not be built.
    if (k + 1 < config_.horizon)
      inner_->step_unobserved(action + k * stride, out);
    else
      inner_->step(action + k * stride, out);
    // Summing the inner counts keeps nested wrappers right; a plain env reports 1 (or 0 if it
    // does not fill the field, which still is one primitive).
    executed += out.info.primitive_steps > 0 ? out.info.primitive_steps : 1;
    total_reward += out.reward;
    any_direction_change = any_direction_change || out.info.direction_change;
    any_idle = any_idle || out.info.idle;
    if (out.terminated || out.truncated) break;
  }
  out.reward = total_reward;
  out.info.primitive_steps = executed;
  out.info.direction_change = any_direction_change;
  out.info.idle = any_idle;
}

}  // namespace parkbench

namespace parkbench {

namespace {

//! Executes one head's choice from `s`; false when it ends the episode.
bool simulate_head(const ParkingEnv& env, const ActionChunkingConfig& chunking, LookaheadState& s,
                   int choice) {
  const int repeats = chunking.mode == ChunkMode::Sequence ? 1 : chunking.horizon;
  for (int k = 0; k < repeats; ++k)
    if (env.simulate(s, choice).outcome != Outcome::Running) return false;
  return true;
}

//! The mask of one head's choices from `s` (Sequence: one primitive; Repeat: `horizon` of it). At
//! a dead end (where step() ends the episode as Stuck) it is 0 in both modes.
PrimitiveMask head_mask(const ParkingEnv& env, const ActionChunkingConfig& chunking,
                        const LookaheadState& s) {
  const ActionMaskKind kind = env.config().action_mask;
  if (chunking.mode == ChunkMode::Sequence) return allowed_primitives(env, s, kind);
  PrimitiveMask mask = 0;
  LookaheadStep step;
  for (int j = 0; j < static_cast<int>(kNumPrimitives); ++j) {
    LookaheadState next = s;
    bool allowed = true;
    for (int k = 0; k < chunking.horizon && allowed; ++k) {
      allowed = simulate_allowed(env, next, j, kind, step);
      if (step.outcome != Outcome::Running) break;  // the rest of the head is not executed
    }
    if (allowed) mask |= PrimitiveMask{1} << j;
  }
  return mask;
}

//! choose_masked_chunk with head 0's mask `first` already known.
int choose_chunk(const ParkingEnv& env, const ActionChunkingConfig& chunking,
                 const LookaheadState& from, PrimitiveMask first, HeadChooser choose, int fill,
                 int* action, std::uint8_t* masks) {
  const int heads = chunking.mode == ChunkMode::Sequence ? chunking.horizon : 1;
  const int choices = static_cast<int>(kNumPrimitives);
  LookaheadState s = from;
  PrimitiveMask mask = first;
  int chosen = 0;
  for (int head = 0; head < heads; ++head) {
    std::uint8_t* row = masks + static_cast<std::ptrdiff_t>(head) * choices;
    for (int j = 0; j < choices; ++j) row[j] = allows(mask, j) ? 1 : 0;
    if (mask == 0) {
      action[head] = fill;
      continue;
    }
    action[head] = choose(head, row);
    ++chosen;
    if (head + 1 < heads)
      mask = simulate_head(env, chunking, s, action[head]) ? head_mask(env, chunking, s) : 0;
  }
  return chosen;
}

}  // namespace

int choose_masked_chunk(const ParkingEnv& env, const ActionChunkingConfig& chunking,
                        const LookaheadState& from, HeadChooser choose, int fill, int* action,
                        std::uint8_t* masks) {
  return choose_chunk(env, chunking, from, head_mask(env, chunking, from), choose, fill, action,
                      masks);
}

int ActionChunking::action_mask(const int* prefix, int head, std::uint8_t* out) const {
  if (!parking_ || !parking_->masks_actions()) {
    if (head == 0) return inner_->action_mask(nullptr, 0, out);
    return Environment::action_mask(prefix, head, out);
  }
  // Sequence: the env computed head 0's mask with its last step.
  PrimitiveMask mask = parking_->current_mask();
  if (mask != 0 && (head > 0 || config_.mode == ChunkMode::Repeat)) {
    LookaheadState s = parking_->lookahead_state();
    bool running = true;
    for (int k = 0; k < head && running; ++k)
      running = simulate_head(*parking_, config_, s, prefix[k]);
    mask = running ? head_mask(*parking_, config_, s) : 0;
  }
  for (int j = 0; j < inner_space_.choices; ++j) out[j] = allows(mask, j) ? 1 : 0;
  return count_allowed(mask);
}

int ActionChunking::choose_masked_action(HeadChooser choose, int fill, int* action,
                                         std::uint8_t* masks) const {
  if (!parking_ || !parking_->masks_actions())
    return Environment::choose_masked_action(choose, fill, action, masks);
  const LookaheadState from = parking_->lookahead_state();
  // Sequence: the env knows head 0's mask (it may have computed it already).
  const PrimitiveMask first = config_.mode == ChunkMode::Sequence || parking_->current_mask() == 0
                                  ? parking_->current_mask()
                                  : head_mask(*parking_, config_, from);
  return choose_chunk(*parking_, config_, from, first, choose, fill, action, masks);
}

}  // namespace parkbench
