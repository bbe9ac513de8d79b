#pragma once
// The Gym-style interface that ParkingEnv and every wrapper implement, so that wrappers
// (action chunking, ...) and algorithms (PPO, ...) compose with any environment.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "parkbench/pose.hpp"

namespace parkbench {

//! Observation layout: ego features, then up to max_points obstacle points (point_dim each, ego
//! frame, normalised) with a validity mask. All float32, as the networks consume them.
struct ObservationSpace {
  int ego_dim {0};
  int max_points {0};
  int point_dim {2};
  float low {-1.0f};   //!< every feature lies in [low, high]
  float high {1.0f};
};

//! MultiDiscrete action space: `heads` independent choices, each in [0, choices).
//! A plain ParkingEnv has heads = 1, choices = 8; a sequence-chunking wrapper has heads = h.
struct ActionSpace {
  int heads {1};
  int choices {8};
};

struct Observation {
  std::vector<float> ego;     //!< ego_dim features
  std::vector<float> points;  //!< max_points * point_dim, nearest first, zero-padded
  std::vector<float> mask;    //!< max_points entries, 1 = real point, 0 = padding
};

enum class Outcome { Running, Goal, Collision, OutOfBounds, Truncated };
const char* to_string(Outcome outcome);

//! Per-step diagnostics (Gym's info dict, typed).
struct StepInfo {
  Outcome outcome {Outcome::Running};
  bool direction_change {false};  //!< this step's motion sign differs from the last non-zero one
  bool idle {false};              //!< this step changed neither pose nor steering
  int steps {0};                  //!< primitive steps taken in this episode
  int primitive_steps {0};        //!< primitive steps executed by this call (chunking: up to h)
  double path_length_m {0.0};     //!< distance travelled in this episode [m]
  int pivots {0};                 //!< direction changes in this episode
  double position_error_m {0.0};  //!< geometric-centre distance to the target's [m]
  double heading_error_rad {0.0}; //!< |heading - target heading| [rad]
  int scenario_index {0};         //!< which scenario of the env's set this episode uses
};

//! Gymnasium's (observation, reward, terminated, truncated, info).
struct StepResult {
  Observation observation;
  double reward {0.0};
  bool terminated {false};  //!< goal, collision or out of bounds
  bool truncated {false};   //!< episode step limit reached
  StepInfo info {};
};

//! Optional overrides for one reset (Gym's `options`).
struct ResetOptions {
  std::optional<int> scenario_index;  //!< which scenario; default: drawn from the env's RNG
  std::optional<Pose> start;          //!< start pose; default: the start sampler's choice
  std::optional<double> start_steer_rad;  //!< initial steering; default 0
};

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
