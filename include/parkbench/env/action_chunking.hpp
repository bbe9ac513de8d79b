#pragma once
// Action chunking as an environment wrapper, paper section 3.5 and appendix F (Algorithm 1):
// one agent decision executes up to h primitive steps of the wrapped environment.
#include <memory>

#include "parkbench/core/field_table.hpp"
#include "parkbench/env/environment.hpp"
#include "parkbench/env/parking_env.hpp"

namespace parkbench {

enum class ChunkMode {
  //! The policy outputs h primitives, one per sub-step (Algorithm 1's a_{t:t+h}):
  //! action_space = {heads = h * inner.heads, choices = inner.choices}.
  Sequence,
  //! The policy outputs one primitive, executed h times: action_space = inner's.
  Repeat,
};
inline constexpr config::Choice<ChunkMode> kChunkModeNames[] = {{"sequence", ChunkMode::Sequence},
                                                                {"repeat", ChunkMode::Repeat}};
const char* to_string(ChunkMode mode);

struct ActionChunkingConfig {
  int horizon{4};                       //!< h, primitive steps per decision (paper: 4) [steps]
  ChunkMode mode{ChunkMode::Sequence};  //!< how the h primitives are encoded in one action
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("horizon", self.horizon);
    v.choice("mode", self.mode, kChunkModeNames);
  }
  void validate() const;
};

//! Wraps any Environment; it owns it (std::unique_ptr), reachable through inner().
//! step() runs up to `horizon` inner steps and returns:
//!  - reward: the sum of the inner rewards (Algorithm 1, R <- R + r);
//!  - terminated / truncated / observation: those of the last inner step executed; the chunk
//!    stops early as soon as an inner step ends the episode;
//!  - info: the last inner step's info (episode counters such as steps, pivots and path length
//!    are cumulative there), with primitive_steps = primitive steps executed by this call (the
//!    sum of the inner results' primitive_steps, so nested wrappers count right) and
//!    direction_change / idle = true if any executed inner step had that flag.
//! reset() forwards unchanged. The inner steps write straight into the caller's StepResult, so
//! the wrapper adds no copy and no allocation per step.
//! Action masks (a ParkingEnv inside, env/action_mask.hpp): head k's mask is the inner env's, in
//! the state that heads 0..k-1 reach (Repeat: a choice is allowed when none of its `horizon`
//! steps is masked); a head after the episode would end has no allowed choice.
class ActionChunking final : public Environment {
public:
  //! Throws parkbench::Error on a null env or an invalid config.
  explicit ActionChunking(std::unique_ptr<Environment> inner,
                          const ActionChunkingConfig& config = {});

  ObservationSpace observation_space() const override { return inner_->observation_space(); }
  ActionSpace action_space() const override;
  using Environment::reset;
  using Environment::step;
  void reset(std::optional<std::uint64_t> seed, const ResetOptions& options,
             StepResult& out) override;
  //! `action` holds action_space().heads integers (see ChunkMode). Never throws.
  void step(const int* action, StepResult& out) override;
  bool masks_actions() const override { return inner_->masks_actions(); }
  //! Simulates the prefix from the inner ParkingEnv's state; another inner env: its head-0 mask
  //! for head 0, every choice for the others.
  int action_mask(const int* prefix, int head, std::uint8_t* out) const override;
  //! As the default, with the prefix simulated once rather than once per head.
  int choose_masked_action(HeadChooser choose, int fill, int* action,
                           std::uint8_t* masks) const override;

  const ActionChunkingConfig& config() const { return config_; }
  Environment& inner() { return *inner_; }
  const Environment& inner() const { return *inner_; }

private:
  std::unique_ptr<Environment> inner_;
  const ParkingEnv* parking_{nullptr};  // inner_ when it is a ParkingEnv (masks need it)
  ActionChunkingConfig config_;
  ActionSpace inner_space_;
};

//! ActionChunking::choose_masked_action's rule from any state `from` of `env` (a look-ahead, a
//! search node) under `chunking`, with env's mask kind: head k's mask goes to masks[k * 8 ..),
//! then choose(k, mask) gives its choice; a head with nothing allowed gets `fill`. Returns the
//! heads chosen by `choose`. Writes horizon heads (Sequence) or one (Repeat).
int choose_masked_chunk(const ParkingEnv& env, const ActionChunkingConfig& chunking,
                        const LookaheadState& from, HeadChooser choose, int fill, int* action,
                        std::uint8_t* masks);

}  // namespace parkbench
