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
