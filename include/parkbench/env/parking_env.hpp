#pragma once
// ParkingEnv: the paper's simulator (sections 3.1-3.4, 4.1) with Gymnasium semantics.
#include <cstdint>
#include <optional>
#include <vector>

#include "parkbench/core/actions.hpp"
#include "parkbench/core/bicycle_model.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/env_config.hpp"
#include "parkbench/env/environment.hpp"
#include "parkbench/env/lookahead.hpp"
#include "parkbench/env/start_sampler.hpp"
#include "parkbench/env/trajectory_point.hpp"
#include "parkbench/env/world.hpp"

namespace parkbench {

class ParkingEnv final : public Environment {
public:
  ParkingEnv(WorldSet worlds, const EnvConfig& config = {});

  ObservationSpace observation_space() const override;
  ActionSpace action_space() const override { return {1, static_cast<int>(kNumPrimitives)}; }
  using Environment::reset;
  using Environment::step;
  void reset(std::optional<std::uint64_t> seed, const ResetOptions& options,
             StepResult& out) override;
  //! Hot path: noexcept, no allocation once `out` was sized by reset(). After termination or
  //! truncation it is a no-op that returns the terminal result again until the next reset().
  void step(const int* action, StepResult& out) noexcept override { advance(action, out, true); }
  //! Skips the observation (the costly part: the point query) unless the episode ends.
  void step_unobserved(const int* action, StepResult& out) noexcept override {
    advance(action, out, false);
  }

  //! Whether EnvConfig::action_mask is not Off.
  bool masks_actions() const override { return config_.action_mask != ActionMaskKind::Off; }
  //! Head 0 only (one head): the primitives allowed from the current state (current_mask()).
  int action_mask(const int* prefix, int head, std::uint8_t* out) const override;
  //! The primitives allowed from the current state under EnvConfig::action_mask, computed on the
  //! first call in a state (all when Off; else none once the episode ended).
  PrimitiveMask current_mask() const;

  //! Default start: the scenario's logged start pose with zero steering.
  void set_start_sampler(StartSampler sampler);
  void set_max_episode_steps(int steps);
  //! Default (empty chooser): uniform over the worlds. Acts from the next reset on.
  void set_scenario_chooser(ScenarioChooser chooser);
  //! One episode step limit per scenario (index = scenario), applied at each reset; empty (the
  //! default): the set_max_episode_steps value for every scenario. Throws parkbench::Error
  //! unless it is empty or has one limit >= 1 per world.
  void set_scenario_step_limits(std::vector<int> limits);

  const EnvConfig& config() const { return config_; }
  const WorldSet& worlds() const { return worlds_; }
  const World& current_world() const;
  const VehicleState& state() const { return state_; }
  //! The current state for simulate(); after the episode ended simulate() only replays its end.
  LookaheadState lookahead_state() const { return {state_, last_direction_, steps_}; }
  //! Advances `s` by `primitive` (clamped like step()'s action) with step()'s dynamics, terminal
  //! checks (collision, out of bounds, goal, in that order) and step limit, in the current
  //! scenario; the env is not changed. Allocation-free. It does not detect Stuck, which is a
  //! property of the successors (allowed_primitives), not of the state itself.
  LookaheadStep simulate(LookaheadState& s, int primitive) const noexcept;
  const std::vector<TrajectoryPoint>& trajectory() const { return trajectory_; }
  //! Writes the observation for the current state (what reset/step return).
  void observe(Observation& out) const;
  //! The observation the env would return in state `s` (look-ahead); like observe(), it sets
  //! observed_point_indices().
  void observe(const LookaheadState& s, Observation& out) const;
  //! The same with `s`'s action mask already known (for ObservationConfig::action_mask_features).
  void observe(const LookaheadState& s, PrimitiveMask mask, Observation& out) const;
  //! Indices (into the current scenario's obstacle_points) behind the last observation's points.
  const std::vector<int>& observed_point_indices() const { return observed_; }

private:
  void advance(const int* action, StepResult& out, bool observe_always) noexcept;
  //! The step from a state where every primitive is masked: ends the episode as Stuck.
  void stuck(StepResult& out) noexcept;
  //! The end of every step, executed or stuck: the episode's counters into `info`, then `out`
  //! and the last step's record (observed when `observe_now`).
  void finish_step(StepInfo& info, double reward, bool terminated, bool truncated, bool observe_now,
                   StepResult& out) noexcept;
  //! Eq. (2)'s terminal event at `s`, Running when none; writes the goal errors.
  Outcome terminal_outcome(const VehicleState& s, double& position_error_m,
                           double& heading_error_rad) const noexcept;
  WorldSet worlds_;
  EnvConfig config_;
  StartSampler sampler_;
  ScenarioChooser chooser_;
  std::vector<int> step_limits_;
  Rng rng_;
  int scenario_index_{0};
  VehicleState state_{};
  int last_direction_{0};
  int steps_{0};
  int pivots_{0};
  double path_length_m_{0.0};
  int max_episode_steps_{1000};
  // current_mask()'s, once known in this state; one env is used by one thread at a time.
  mutable PrimitiveMask mask_{kAllPrimitives};
  mutable bool mask_known_{true};
  bool dead_start_{false};    // the episode's start has no allowed primitive
  bool stands_still_{false};  // some primitive has ds = 0
  std::vector<TrajectoryPoint> trajectory_;
  mutable std::vector<int> observed_;
  // The episode's last step result, replayed by step() after termination or truncation.
  double last_reward_{0.0};
  bool last_terminated_{false};
  bool last_truncated_{false};
  StepInfo last_info_{};
};

}  // namespace parkbench
