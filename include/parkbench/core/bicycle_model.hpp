#pragma once
// Discrete kinematic bicycle model, paper Eq. (1).
#include <algorithm>
#include <cmath>

#include "parkbench/core/vehicle.hpp"

namespace parkbench {

//! Full ego state: rear-axle pose plus front-wheel steering angle.
struct VehicleState {
  Pose pose{};
  double steer_rad{0.0};  //!< front-wheel angle [rad], |steer| <= max_steer_rad
};

//! One discrete control: displacement along the heading and steering increment.
struct Control {
  double ds_m{0.0};        //!< signed displacement [m] (+ forward, - reverse)
  double dsteer_rad{0.0};  //!< steering increment [rad]
};

//! Sign of a displacement: +1 forward, -1 reverse, 0 no motion.
inline int motion_sign(double ds_m) { return ds_m > 0.0 ? 1 : (ds_m < 0.0 ? -1 : 0); }

//! Eq. (1): the steering increment is applied and clamped first, then the pose moves by ds along
//! the heading and the heading turns by ds / W_B * tan(delta). Heading normalised to [-pi, pi].
inline VehicleState bicycle_step(const VehicleState& state, const Control& control,
                                 const VehicleParams& vehicle) {
  VehicleState next;
  next.steer_rad = std::clamp(state.steer_rad + control.dsteer_rad, -vehicle.max_steer_rad,
                              vehicle.max_steer_rad);
  const double heading = state.pose.heading_rad;
  next.pose.x = state.pose.x + control.ds_m * std::cos(heading);
  next.pose.y = state.pose.y + control.ds_m * std::sin(heading);
  next.pose.heading_rad =
      normalize_angle(heading + control.ds_m / vehicle.wheelbase * std::tan(next.steer_rad));
  return next;
}

}  // namespace parkbench
