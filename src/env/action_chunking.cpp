#include "parkbench/env/action_chunking.hpp"

#include <string>

#include "parkbench/core/error.hpp"

namespace parkbench {

const char* to_string(ChunkMode mode) {
  switch (mode) {
    case ChunkMode::Sequence:
      return "sequence";
    case ChunkMode::Repeat:
      return "repeat";
  }
  return "unknown";
}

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

bool ActionChunking::simulate_head(LookaheadState& s, int choice) const {
  const int repeats = config_.mode == ChunkMode::Sequence ? 1 : config_.horizon;
  for (int k = 0; k < repeats; ++k)
    if (parking_->simulate(s, choice).outcome != Outcome::Running) return false;
  return true;
}

// At a dead end (where step() ends the episode as Stuck) it is 0 in both modes.
PrimitiveMask ActionChunking::head_mask(const LookaheadState& s) const {
  const ActionMaskKind kind = parking_->config().action_mask;
  if (config_.mode == ChunkMode::Sequence) return allowed_primitives(*parking_, s, kind);
  PrimitiveMask mask = 0;
  LookaheadStep step;
  for (int j = 0; j < static_cast<int>(kNumPrimitives); ++j) {
    LookaheadState next = s;
    bool allowed = true;
    for (int k = 0; k < config_.horizon && allowed; ++k) {
      allowed = simulate_allowed(*parking_, next, j, kind, step);
      if (step.outcome != Outcome::Running) break;  // the rest of the head is not executed
    }
    if (allowed) mask |= PrimitiveMask{1} << j;
  }
  return mask;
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
    for (int k = 0; k < head && running; ++k) running = simulate_head(s, prefix[k]);
    mask = running ? head_mask(s) : 0;
  }
  for (int j = 0; j < inner_space_.choices; ++j) out[j] = allows(mask, j) ? 1 : 0;
  return count_allowed(mask);
}

int ActionChunking::choose_masked_action(HeadChooser choose, int fill, int* action,
                                         std::uint8_t* masks) const {
  if (!parking_ || !parking_->masks_actions())
    return Environment::choose_masked_action(choose, fill, action, masks);
  const ActionSpace space = action_space();
  LookaheadState s = parking_->lookahead_state();
  // Sequence: the env computed head 0's mask with its last step.
  PrimitiveMask mask = config_.mode == ChunkMode::Sequence || parking_->current_mask() == 0
                           ? parking_->current_mask()
                           : head_mask(s);
  int chosen = 0;
  for (int head = 0; head < space.heads; ++head) {
    std::uint8_t* row = masks + static_cast<std::ptrdiff_t>(head) * space.choices;
    for (int j = 0; j < space.choices; ++j) row[j] = allows(mask, j) ? 1 : 0;
    if (mask == 0) {
      action[head] = fill;
      continue;
    }
    action[head] = choose(head, row);
    ++chosen;
    if (head + 1 < space.heads) mask = simulate_head(s, action[head]) ? head_mask(s) : 0;
  }
  return chosen;
}

}  // namespace parkbench
