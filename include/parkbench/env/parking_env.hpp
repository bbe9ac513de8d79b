#pragma once
// ParkingEnv: the paper's simulator (sections 3.1-3.4, 4.1) with Gymnasium semantics.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "parkbench/actions.hpp"
#include "parkbench/bicycle_model.hpp"
#include "parkbench/collision.hpp"
#include "parkbench/environment.hpp"
#include "parkbench/rng.hpp"
#include "parkbench/scenario.hpp"

namespace parkbench {

//! Eq. (2) reward terms.
struct RewardConfig {
  double goal {3.0};                //!< R_g, on reaching the target
  double collision {-3.0};          //!< R_c
  double out_of_bounds {-3.0};      //!< R_out
  double direction_change {-0.01};  //!< R_gear, per forward <-> reverse switch
  double idle {-0.2};               //!< R_idle, per step that changes nothing
  double time {-0.01};              //!< R_time, every step
  //! Not in the paper: a collision or out-of-bounds ending is also charged R_time for every step
  //! left until the step limit. Without it, with gamma = 1, crashing early (-3) beats running
  //! out of time (-0.01 x 400 .. 1000 steps), and a policy unsure of a start learns to crash.
  bool charge_remaining_time {false};
  void validate() const;
};

//! Which N obstacle points the observation shows.
enum class PointSelection {
  //! The N nearest to the rear axle, nearest first. At 0.1 m contour spacing 64 points cover
  //! only ~6 m of the nearest wall, so the car is blind to the other side of its slot.
  Nearest,
  //! Lidar-like: the nearest point (to the geometric centre) in each of N equal angular sectors
  //! around the centre, in the ego frame, in sector order; empty sectors are masked.
  Sectors,
};

struct ObservationConfig {
  int max_points {64};           //!< N obstacle points observed (N sectors for Sectors)
  double sensing_range_m {12.0}; //!< points farther from the rear axle are masked; positions are divided by it [m]
  PointSelection selection {PointSelection::Sectors};
  void validate() const;
};

struct EnvConfig {
  VehicleParams vehicle {};
  ActionSet actions {};
  RewardConfig reward {};
  ObservationConfig observation {};
  CollisionConfig collision {};
  double goal_position_tol_m {0.2};                //!< geometric-centre distance tolerance [m]
  double goal_heading_tol_rad {deg_to_rad(3.0)};   //!< heading tolerance [rad]
  int max_episode_steps {1000};                    //!< truncation limit [primitive steps]
  //! Out of bounds: the rear axle leaves the box around start, target and obstacle points,
  //! grown by this margin [m].
  double bounds_margin_m {3.0};
  void validate() const;
};

//! Axis-aligned box in the world frame.
struct Bounds {
  double min_x {0.0}, min_y {0.0}, max_x {0.0}, max_y {0.0};  //!< [m]
  bool contains(const Point2& p) const {
    return p.x >= min_x && p.x <= max_x && p.y >= min_y && p.y <= max_y;
  }
};

//! atan2 to within 2e-5 rad and several times cheaper than std::atan2 (observation hot path).
double fast_atan2(double y, double x);
//! Sector in [0, sectors) of the direction (dx, dy): equal sectors counter-clockwise from +x.
int angular_sector(double dx, double dy, int sectors);

//! A scenario prepared for simulation: collision checker, point index and bounds, built once and
//! shared (read-only) by every env that uses it.
class World {
public:
  World(Scenario scenario, const EnvConfig& config);
  const Scenario& scenario() const { return scenario_; }
  const CollisionChecker& checker() const { return checker_; }
  const Bounds& bounds() const { return bounds_; }
  //! Writes the indices of the obstacle points within `range` of `p`, nearest first, at most
  //! `max_count` of them, into `out` (resized; no allocation once its capacity suffices).
  void nearest_points(const Point2& p, double range, int max_count, std::vector<int>& out) const;
  //! Writes, for each of `sectors` equal angular sectors around `center` (sector 0 starts at
  //! `heading_rad`, counter-clockwise), the index of the point nearest to `center` among those
  //! within `range` of `p`, in sector order, skipping empty sectors. Ties: the smaller index.
  void sector_points(const Point2& p, const Point2& center, double heading_rad, double range,
                     int sectors, std::vector<int>& out) const;

private:
  Scenario scenario_;
  CollisionChecker checker_;
  Bounds bounds_;
  struct PointGrid;
  std::shared_ptr<const PointGrid> grid_;
};

using WorldSet = std::vector<std::shared_ptr<const World>>;
WorldSet make_worlds(const std::vector<Scenario>& scenarios, const EnvConfig& config);

//! Chooses the start state of an episode (the curriculum plugs in here).
//! Must be thread-compatible: each env owns its own sampler or calls a const one.
using StartSampler = std::function<VehicleState(const World& world, int scenario_index, Rng& rng)>;
//! Chooses the scenario (index into the env's WorldSet) of an episode whose ResetOptions name
//! none, from the env's RNG (the automatic curriculum plugs in here). Same rules as StartSampler.
using ScenarioChooser = std::function<int(Rng& rng)>;

//! One recorded sample of the episode's trajectory.
struct TrajectoryPoint {
  VehicleState state {};
  int direction {0};  //!< sign of the motion that led here: +1, -1, or 0 (start / steer only)
};

//! The part of ParkingEnv's state that one step reads and changes, for look-ahead:
//! ParkingEnv::simulate() advances a copy by the env's own rules and leaves the env alone.
struct LookaheadState {
  VehicleState vehicle {};
  int last_direction {0};  //!< sign of the last non-zero displacement (0: none yet)
  int steps {0};           //!< primitive steps taken in the episode
};

//! What one simulated step did.
struct LookaheadStep {
  Outcome outcome {Outcome::Running};  //!< Truncated once the step limit is reached
  bool direction_change {false};
};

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
  //! scenario; the env is not changed. Allocation-free.
  LookaheadStep simulate(LookaheadState& s, int primitive) const noexcept;
  const std::vector<TrajectoryPoint>& trajectory() const { return trajectory_; }
  //! Writes the observation for the current state (what reset/step return).
  void observe(Observation& out) const { observe(lookahead_state(), out); }
  //! The observation the env would return in state `s` (look-ahead); like observe(), it sets
  //! observed_point_indices().
  void observe(const LookaheadState& s, Observation& out) const;
  //! Indices (into the current scenario's obstacle_points) behind the last observation's points.
  const std::vector<int>& observed_point_indices() const { return observed_; }

private:
  void advance(const int* action, StepResult& out, bool observe_always) noexcept;
  //! Eq. (2)'s terminal event at `s`, Running when none; writes the goal errors.
  Outcome terminal_outcome(const VehicleState& s, double& position_error_m,
                           double& heading_error_rad) const noexcept;
  WorldSet worlds_;
  EnvConfig config_;
  StartSampler sampler_;
  ScenarioChooser chooser_;
  std::vector<int> step_limits_;
  Rng rng_;
  int scenario_index_ {0};
  VehicleState state_ {};
  int last_direction_ {0};
  int steps_ {0};
  int pivots_ {0};
  double path_length_m_ {0.0};
  int max_episode_steps_ {1000};
  std::vector<TrajectoryPoint> trajectory_;
  mutable std::vector<int> observed_;
  // The episode's last step result, replayed by step() after termination or truncation.
  double last_reward_ {0.0};
  bool last_terminated_ {false};
  bool last_truncated_ {false};
  StepInfo last_info_ {};
};

}  // namespace parkbench
