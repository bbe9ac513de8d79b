#pragma once
// The motion limits a trajectory respects and a tracked vehicle obeys: speed, acceleration,
// jerk, steering rate and lateral acceleration. The steering angle's limit is the vehicle's own
// (VehicleParams::max_steer_rad).
#include "parkbench/core/field_table.hpp"

namespace parkbench::trajectory {

struct MotionLimits {
  double max_speed_mps{2.0};           //!< |v| [m/s]; a parking manoeuvre, not a drive
  double max_accel_mps2{1.0};          //!< |a|, the same for speeding up and braking [m/s^2]
  double max_jerk_mps3{2.0};           //!< |da/dt| [m/s^3]
  double max_steer_rate_radps{0.5};    //!< |d steer / dt| of the front wheels [rad/s]
  double max_lateral_accel_mps2{1.0};  //!< v^2 * |curvature| [m/s^2]

  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("max_speed_mps", self.max_speed_mps);
    v.field("max_accel_mps2", self.max_accel_mps2);
    v.field("max_jerk_mps3", self.max_jerk_mps3);
    v.field("max_steer_rate_radps", self.max_steer_rate_radps);
    v.field("max_lateral_accel_mps2", self.max_lateral_accel_mps2);
  }
  //! TPCAP 2022's limits (shared/tpcap/README.md): |v| <= 2.5 m/s, |a| <= 1 m/s^2,
  //! |steer rate| <= 0.5 rad/s; it sets no jerk or lateral limit, so those keep the defaults.
  static MotionLimits tpcap();
  //! Throws parkbench::Error naming the first field that is not finite and > 0.
  void validate() const;
};

}  // namespace parkbench::trajectory
