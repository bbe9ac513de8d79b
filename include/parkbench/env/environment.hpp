#pragma once
// The Gym-style interface that ParkingEnv and every wrapper implement, so that wrappers
// (action chunking, ...) and algorithms (PPO, ...) compose with any environment.
#include <cstdint>
#include <optional>
#include <vector>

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
