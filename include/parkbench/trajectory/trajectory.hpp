#pragma once
// A time-stamped trajectory: a smoothed path (trajectory/smoother.hpp) driven with a speed
// profile per gear segment (trajectory/speed_profile.hpp), a stop at every gear change, and
// samples of (t, x, y, yaw, v, a, steering, gear) every dt_s.
//
// Each segment is driven at one cruise speed, the largest that keeps every limit everywhere on
// it: max_speed, the lateral acceleration (v^2 |curvature|) and the steering rate
// (v |d steer / ds|). The profile's speed never exceeds it, so the limits hold at every point
// whatever the profile's phase. At a gear change the car stands still until its steering has
// turned, at the steering-rate limit, from the end of one segment to the start of the next.
#include <cstddef>
#include <vector>

#include "parkbench/core/pose.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/trajectory/motion_limits.hpp"
#include "parkbench/trajectory/smoother.hpp"
#include "parkbench/trajectory/speed_profile.hpp"

namespace parkbench::trajectory {

struct TrajectoryConfig {
  double dt_s{0.05};       //!< spacing of the samples in time [s]
  double min_stop_s{0.5};  //!< the shortest stand-still at a gear change [s]
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("dt_s", self.dt_s);
    v.field("min_stop_s", self.min_stop_s);
  }
  //! Throws parkbench::Error naming the field: dt_s in (0, 1], min_stop_s in [0, 60].
  void validate() const;
};

//! One sample. v and a are signed along the vehicle's x axis (negative speed in reverse).
struct TrajectoryPoint {
  double t_s{0.0};         //!< time from the start [s]
  Pose pose{};             //!< rear axle; pose.heading_rad is the yaw
  double v_mps{0.0};       //!< speed, signed by the gear [m/s]
  double a_mps2{0.0};      //!< acceleration, signed as v [m/s^2]
  double steer_rad{0.0};   //!< front-wheel angle [rad]
  double curvature{0.0};   //!< tan(steer) / wheelbase [1/m]
  int gear{1};             //!< +1 forward, -1 reverse
  std::size_t segment{0};  //!< index into Trajectory::segments
};

//! One piece (a gear segment or part of one) in time: its path, its profile, when it is driven.
struct TrajectorySegment {
  SmoothedSegment path;    //!< the piece's poses
  SpeedProfile profile;    //!< speed along it, from rest to rest
  double start_s{0.0};     //!< time the segment starts moving [s]
  double stop_s{0.0};      //!< stand-still after it, before the next starts (0 for the last) [s]
  double cruise_mps{0.0};  //!< the speed limit the profile was built with [m/s]

  double end_s() const { return start_s + profile.duration_s(); }
  //! The reference at time t (clamped to the segment's own span): the pose and steering at the
  //! profile's arc length, speed and acceleration signed by the gear.
  TrajectoryPoint at(double t_s) const;
};

struct Trajectory {
  std::vector<TrajectorySegment> segments;  //!< the pieces, in driving order
  std::vector<TrajectoryPoint> points;      //!< every dt_s, plus each segment's start and end
  double duration_s() const { return points.empty() ? 0.0 : points.back().t_s; }
};

//! Times the smoothed path (see the top of this file). Throws parkbench::Error on an invalid
//! config, limits or vehicle. An empty path gives an empty trajectory.
Trajectory make_trajectory(const SmoothedPath& path, const VehicleParams& vehicle,
                           const MotionLimits& limits = {}, const TrajectoryConfig& config = {});

//! The largest value of each limited quantity over a trajectory's samples, to check against
//! MotionLimits (jerk and steering rate as differences between consecutive samples).
struct LimitUsage {
  double max_speed_mps{0.0}, max_accel_mps2{0.0}, max_jerk_mps3{0.0};
  double max_steer_rad{0.0}, max_steer_rate_radps{0.0}, max_lateral_accel_mps2{0.0};
  //! Every maximum within its limit, up to `tolerance` (relative) for the sampling.
  bool within(const MotionLimits& limits, const VehicleParams& vehicle,
              double tolerance = 1e-3) const;
};
LimitUsage limit_usage(const Trajectory& trajectory);

}  // namespace parkbench::trajectory
