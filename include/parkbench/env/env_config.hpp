#pragma once
// The configuration of ParkingEnv: vehicle, actions, Eq. (2) rewards, observation, collision
// checks and goal tolerances.
#include "parkbench/core/actions.hpp"
#include "parkbench/core/collision_config.hpp"
#include "parkbench/core/pose.hpp"
#include "parkbench/core/vehicle.hpp"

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

}  // namespace parkbench
