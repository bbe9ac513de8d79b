#pragma once
// The Gym-style interface that ParkingEnv and every wrapper implement, so that wrappers
// (action chunking, ...) and algorithms (PPO, ...) compose with any environment.
#include <cstdint>
#include <optional>
#include <vector>

#include "parkbench/env/action_mask.hpp"
#include "parkbench/env/reset_options.hpp"
#include "parkbench/env/spaces.hpp"
#include "parkbench/env/step_result.hpp"

namespace parkbench {

class Environment {
public:
  virtual ~Environment() = default;
  virtual ObservationSpace observation_space() const = 0;
  virtual ActionSpace action_space() const = 0;
  //! Starts an episode. A seed reseeds the env's RNG (as Gymnasium's reset(seed=...));
  //! without one the RNG stream continues. Writes the first observation into `out`.
  virtual void reset(std::optional<std::uint64_t> seed, const ResetOptions& options,
                     StepResult& out) = 0;
  //! Applies one action (action_space().heads integers). Hot path: never throws, no allocation.
  //! An out-of-range action index is clamped into range.
  virtual void step(const int* action, StepResult& out) = 0;
  //! As step(), except that `out.observation` may be left stale unless the step ends the
  //! episode: for wrappers that overwrite it anyway (ActionChunking's inner sub-steps), so that
  //! an env can skip building it. Everything else in `out` is as step() would give.
  virtual void step_unobserved(const int* action, StepResult& out) { step(action, out); }

  // Action masks (env/action_mask.hpp), in sb3-contrib's MaskablePPO convention: the env tells
  // which actions are allowed; step() still executes any action it is given.
  //! Whether this env masks actions (ParkingEnv: EnvConfig::action_mask is not "off").
  virtual bool masks_actions() const { return false; }
  //! Gymnasium's action_masks() for head `head` of the next action, given that heads [0, head)
  //! take prefix[0 .. head) (prefix may be null for head 0): out[j] = 1 when choice j is allowed,
  //! else 0 (action_space().choices bytes). Returns the number allowed; 0 also when the prefix
  //! ends the episode before `head` runs (the env would not execute it). Default, an env without
  //! masks: every choice allowed. Never throws, no allocation.
  virtual int action_mask(const int* prefix, int head, std::uint8_t* out) const;
  //! Chooses the next action head by head under the masks: head k's mask (action_mask with the
  //! heads chosen so far) goes to masks[k * choices ..), then choose(k, mask) gives its choice.
  //! A head with no allowed choice (a dead end, or the episode ends before it) gets `fill`
  //! without a call to choose. Returns the heads chosen by `choose`; 0 at a dead end, where
  //! step() then ends the episode as Stuck. Never throws (unless `choose` does).
  virtual int choose_masked_action(HeadChooser choose, int fill, int* action,
                                   std::uint8_t* masks) const;

  // Conveniences for users and tests (they allocate).
  StepResult reset(std::optional<std::uint64_t> seed = std::nullopt,
                   const ResetOptions& options = {}) {
    StepResult out;
    reset(seed, options, out);
    return out;
  }
  StepResult step(int action) {
    std::vector<int> actions(static_cast<std::size_t>(action_space().heads), action);
    StepResult out;
    step(actions.data(), out);
    return out;
  }
};

}  // namespace parkbench
