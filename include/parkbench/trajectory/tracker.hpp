#pragma once
// Closed-loop tracking: the kinematic bicycle model (core/bicycle_model.hpp, in continuous time)
// with limits on the steering angle, the steering rate and the acceleration, driven along a
// trajectory (trajectory/trajectory.hpp) by a path tracker and a speed controller.
//
// Both trackers work at the rear axle in the frame of travel (the heading turned by pi in
// reverse), where forward and reverse driving obey the same equations: the rear axle moves along
// the travel heading psi and psi turns at |v| * kappa_travel, with kappa_travel = gear *
// tan(steer) / wheelbase.
// - Pure pursuit (Coulter 1992): the arc through the path point lookahead metres ahead,
//   kappa_travel = 2 sin(alpha) / lookahead. Exact on a circle, cuts corners where the
//   curvature changes.
// - Stanley (Hoffmann et al. 2007): steer = the heading error + atan(k e / (k_soft + v)),
//   here on the rear axle's cross-track error e, added to the trajectory's own steering as the
//   feedforward; stable in both gears at the rear axle.
// The speed controller adds feedback on the speed error and the along-path error to the
// trajectory's acceleration. The car stops at each gear change before the next segment starts.
#include <cstddef>
#include <vector>

#include "parkbench/core/field_table.hpp"
#include "parkbench/core/path_point.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/trajectory/motion_limits.hpp"
#include "parkbench/trajectory/trajectory.hpp"

namespace parkbench::trajectory {

enum class TrackerKind { PurePursuit, Stanley };
const char* to_string(TrackerKind kind);
inline constexpr config::Choice<TrackerKind> kTrackerKindNames[] = {
    {"stanley", TrackerKind::Stanley}, {"pure_pursuit", TrackerKind::PurePursuit}};

struct TrackerConfig {
  TrackerKind kind{TrackerKind::Stanley};  //!< the path tracker
  double dt_s{0.01};                       //!< simulation step [s]
  double lookahead_min_m{1.0};             //!< pure pursuit: the lookahead at standstill [m]
  double lookahead_gain_s{0.5};            //!< pure pursuit: lookahead grows by this times |v| [s]
  //! Stanley's k [1/s]. Gentle: a path at full lock leaves the car no room to steer back from
  //! an overshoot, so a stiff gain ratchets the car outwards (0.25 chosen on validation scenes,
  //! docs/trajectory.md).
  double stanley_gain{0.25};
  double stanley_soft_mps{0.5};  //!< Stanley's softening speed [m/s]
  double heading_gain{1.0};      //!< Stanley: weight of the heading error
  double speed_gain{2.0};        //!< acceleration per speed error [1/s]
  double position_gain{1.0};     //!< acceleration per along-path error [1/s^2]
  double settle_s{3.0};          //!< time allowed after the trajectory's end to come to rest [s]
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.choice("kind", self.kind, kTrackerKindNames);
    v.field("dt_s", self.dt_s);
    v.field("lookahead_min_m", self.lookahead_min_m);
    v.field("lookahead_gain_s", self.lookahead_gain_s);
    v.field("stanley_gain", self.stanley_gain);
    v.field("stanley_soft_mps", self.stanley_soft_mps);
    v.field("heading_gain", self.heading_gain);
    v.field("speed_gain", self.speed_gain);
    v.field("position_gain", self.position_gain);
    v.field("settle_s", self.settle_s);
  }
  //! Throws parkbench::Error naming the field: dt_s in (0, 0.1], the rest finite and >= 0
  //! (lookahead_min_m > 0).
  void validate() const;
};

//! What the tracked car did.
struct TrackResult {
  std::vector<PathPoint> driven;     //!< the rear axle at every step, a path as planners give
  std::vector<double> times_s;       //!< the time of each driven point
  double max_lateral_error_m{0.0};   //!< distance of the rear axle from the segment's path
  double mean_lateral_error_m{0.0};  //!< over all steps
  double duration_s{0.0};            //!< until the car rests at the end [s]
  bool settled{false};               //!< came to rest within settle_s after the trajectory
};

//! Simulates the car from the trajectory's first pose and steering, at rest. Throws
//! parkbench::Error on an invalid config, limits or vehicle; an empty trajectory drives nothing.
TrackResult track(const Trajectory& trajectory, const VehicleParams& vehicle,
                  const MotionLimits& limits = {}, const TrackerConfig& config = {});

}  // namespace parkbench::trajectory
