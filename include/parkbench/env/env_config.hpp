#pragma once
// The configuration of ParkingEnv: vehicle, actions, Eq. (2) rewards, observation, collision
// checks and goal tolerances.
#include "parkbench/core/actions.hpp"
#include "parkbench/core/collision_config.hpp"
#include "parkbench/core/field_table.hpp"
#include "parkbench/core/pose.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/env/action_mask.hpp"

namespace parkbench {

//! Eq. (2) reward terms.
struct RewardConfig {
  double goal{3.0};                //!< R_g, on reaching the target
  double collision{-3.0};          //!< R_c
  double out_of_bounds{-3.0};      //!< R_out
  double direction_change{-0.01};  //!< R_gear, per forward <-> reverse switch
  double idle{-0.2};               //!< R_idle, per step that changes nothing
  double time{-0.01};              //!< R_time, every step
  //! Not in the paper: a collision or out-of-bounds ending is also charged R_time for every step
  //! left until the step limit. Without it, with gamma = 1, crashing early (-3) beats running
  //! out of time (-0.01 x 400 .. 1000 steps), and a policy unsure of a start learns to crash.
  bool charge_remaining_time{false};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("goal", self.goal);
    v.field("collision", self.collision);
    v.field("out_of_bounds", self.out_of_bounds);
    v.field("direction_change", self.direction_change);
    v.field("idle", self.idle);
    v.field("time", self.time);
    // Checkpoints older than the field ran without it.
    v.field("charge_remaining_time", self.charge_remaining_time, config::checkpoint_legacy("0"));
  }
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

inline constexpr config::Choice<PointSelection> kPointSelectionNames[] = {
    {"nearest", PointSelection::Nearest}, {"sectors", PointSelection::Sectors}};

struct ObservationConfig {
  int max_points{64};  //!< N obstacle points observed (N sectors for Sectors)
  double sensing_range_m{
      12.0};  //!< points farther from the rear axle are masked; positions are divided by it [m]
  PointSelection selection{PointSelection::Sectors};
  //! Appends the action mask of the current state (EnvConfig::action_mask, one 0/1 feature per
  //! primitive) to the ego features, as HOPE feeds it to its network: ego_dim 6 + 8.
  bool action_mask_features{false};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("max_points", self.max_points);
    v.field("sensing_range_m", self.sensing_range_m);
    // Checkpoints older than the field observed the nearest points (0 = Nearest).
    v.choice("point_selection", self.selection, kPointSelectionNames,
             config::checkpoint_legacy("0"));
    // Checkpoints older than the field had 6 ego features.
    v.field("action_mask_features", self.action_mask_features, config::checkpoint_legacy("0"));
  }
  void validate() const;
};

struct EnvConfig {
  VehicleParams vehicle{};
  ActionSet actions{};
  RewardConfig reward{};
  ObservationConfig observation{};
  CollisionConfig collision{};
  double goal_position_tol_m{0.2};               //!< geometric-centre distance tolerance [m]
  double goal_heading_tol_rad{deg_to_rad(3.0)};  //!< heading tolerance [rad]
  int max_episode_steps{1000};                   //!< truncation limit [primitive steps]
  //! Out of bounds: the rear axle leaves the box around start, target and obstacle points,
  //! grown by this margin [m].
  double bounds_margin_m{3.0};
  //! Which primitives the env masks before each decision (env/action_mask.hpp); a state with none
  //! allowed ends the episode as Stuck.
  ActionMaskKind action_mask{ActionMaskKind::Exact};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.object("vehicle", self.vehicle);
    v.object("actions", self.actions);
    v.object("reward", self.reward);
    v.object("observation", self.observation);
    v.object("collision", self.collision);
    v.field("goal_position_tol_m", self.goal_position_tol_m);
    v.angle("goal_heading_tol_rad", self.goal_heading_tol_rad);
    v.field("max_episode_steps", self.max_episode_steps);
    v.field("bounds_margin_m", self.bounds_margin_m);
    // Checkpoints older than the field ran unmasked (0 = Off).
    v.choice("action_mask", self.action_mask, kActionMaskNames, config::checkpoint_legacy("0"));
  }
  void validate() const;
};

}  // namespace parkbench
