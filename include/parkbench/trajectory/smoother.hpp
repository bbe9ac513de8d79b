#pragma once
// Smoothing a planned path gear segment by gear segment into a curvature-continuous one.
//
// Each segment's curvature, read off the planner's poses (piecewise constant between them: the
// steering of Hybrid A*'s primitives, with jumps), is replaced by its moving average over a
// window of window_m metres of arc. A box filter turns every curvature step into a linear ramp,
// a clothoid, so the curvature becomes continuous with a bounded rate, and it leaves a constant
// curvature alone: a circle stays a circle, a straight line stays straight. Driving the filtered
// curvature from the segment's start pose misses its end pose by a little; shooting closes the
// gap exactly (Gauss-Newton on two curvature bumps sin(k pi s / L), k = 1, 2, and the
// segment's length), so the segment still ends at the planner's cusp, with its heading.
//
// A piece no window can smooth within the vehicle's curvature limit (a full-lock S-bend of
// Hybrid A*: no continuous curvature within the limit stays close to it) is cut at its largest
// curvature jump, where the car stops and steers in place, and each part is smoothed on its own.
//
// Every output pose is checked against the obstacles grown by margin_m, or by more where the
// planner's own piece keeps more: a smoothing that cuts a corner must not eat the clearance a
// planner left for the car to be tracked in (keep_clearance_m). A piece that collides is
// smoothed again with half the window, down to min_window_m; if every window collides, the
// planner's own piece is kept (the outcome says so), cut where its steering jumps, so that the
// car stops to steer there instead of crawling through the jump.
#include <cstddef>
#include <vector>

#include "parkbench/core/field_table.hpp"
#include "parkbench/core/path_point.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/core/vehicle.hpp"

namespace parkbench::trajectory {

struct SmootherConfig {
  double window_m{2.0};       //!< moving-average window of the curvature [m of arc]
  double min_window_m{0.25};  //!< the smallest window collision repair tries [m]
  double step_m{0.05};        //!< spacing of the output poses [m]
  double margin_m{0.0};       //!< clearance every output pose must keep from the obstacles [m]
  //! Up to this much of the planner's own clearance is kept: a piece whose plan stays c clear
  //! of every obstacle is smoothed only where the smoothed poses stay clear by the largest of
  //! keep_clearance_m, keep_clearance_m / 2, keep_clearance_m / 4 that is <= c (and by margin_m
  //! at least). 0: only margin_m [m].
  double keep_clearance_m{0.01};
  //! Segments shorter than this are too short to smooth and are kept as planned [m].
  double min_segment_m{0.2};
  //! A plan may end anywhere within the goal tolerance, and one that ends at its edge leaves the
  //! tracker nothing: where the plan ends within target_aim_m (geometric centre) and
  //! target_aim_rad of the scenario's target, the last piece is smoothed to end on the target
  //! itself, if such a smoothing is clear; else it ends where the plan does. 0 and 0: never.
  //! The defaults are the evaluator's tolerance (score::SuccessCriteria).
  double target_aim_m{0.2};
  double target_aim_rad{deg_to_rad(3.0)};
  //! The field table (core/field_table.hpp): JSON in trajectory/trajectory_config_json.hpp.
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("window_m", self.window_m);
    v.field("min_window_m", self.min_window_m);
    v.field("step_m", self.step_m);
    v.field("margin_m", self.margin_m);
    v.field("keep_clearance_m", self.keep_clearance_m);
    v.field("min_segment_m", self.min_segment_m);
    v.field("target_aim_m", self.target_aim_m);
    v.angle("target_aim_rad", self.target_aim_rad);
  }
  //! Throws parkbench::Error naming the field: windows > 0 with min_window_m <= window_m,
  //! step_m in (0, 0.1], margin_m and keep_clearance_m in [0, 5] (the collision checker's
  //! bound), min_segment_m >= 0, target_aim_m in [0, 1] and target_aim_rad in [0, 10 deg].
  void validate() const;
};

//! What became of one gear segment.
enum class SegmentOutcome {
  Smoothed,  //!< smoothed with the full window
  Repaired,  //!< the full window collided; a smaller one did not
  Kept,      //!< every window collided (or the shooting failed): the planner's segment is kept
  Short,     //!< shorter than min_segment_m: kept as planned
};
inline constexpr config::Choice<SegmentOutcome> kSegmentOutcomeNames[] = {
    {"smoothed", SegmentOutcome::Smoothed},
    {"repaired", SegmentOutcome::Repaired},
    {"kept", SegmentOutcome::Kept},
    {"short", SegmentOutcome::Short}};
const char* to_string(SegmentOutcome outcome);

//! One piece of a smoothed path, driven without stopping (a gear segment, or a part of one):
//! poses at arc lengths s from the piece's start.
struct SmoothedSegment {
  int direction{1};               //!< +1 forward, -1 reverse
  std::vector<PathPoint> points;  //!< first = the segment's start, last = its end (a cusp)
  std::vector<double> s_m;        //!< arc length of each point from the first [m]
  std::vector<double> curvature;  //!< tan(steer) / wheelbase at each point [1/m]
  SegmentOutcome outcome{SegmentOutcome::Smoothed};
  double window_m{0.0};         //!< the window used (0 when kept)
  double max_deviation_m{0.0};  //!< largest distance of a point from the planner's segment [m]
  bool collides{false};         //!< a point touches the obstacles grown by the margin
  //! Starts with a stop to steer in place inside its gear segment (at a curvature jump that could
  //! not be smoothed), rather than at a cusp or the start.
  bool steer_stop{false};

  double length_m() const { return s_m.empty() ? 0.0 : s_m.back(); }
};

struct SmoothedPath {
  std::vector<SmoothedSegment> segments;  //!< the pieces, in driving order
  bool on_target{false};  //!< the last piece ends on the target, not where the plan ends
  //! Pieces where the smoothed path collided and the planner's was kept.
  std::size_t kept() const;
  //! All points in driving order, each cusp once: a path as a planner returns it.
  std::vector<PathPoint> path() const;
};

//! The planner's path cut at every change of direction; each piece holds both its end points
//! (a cusp ends one piece and starts the next). Repeated poses are dropped; a point with
//! direction 0 continues the direction before it. Fewer than two distinct poses: no piece.
std::vector<std::vector<PathPoint>> split_gear_segments(const std::vector<PathPoint>& path);

//! Smooths every gear segment of `path` (see the top of this file) against all obstacles of
//! `scenario` grown by config.margin_m (or the plan's own clearance, config.keep_clearance_m).
//! Throws parkbench::Error on an invalid config or vehicle.
SmoothedPath smooth_path(const std::vector<PathPoint>& path, const Scenario& scenario,
                         const VehicleParams& vehicle, const SmootherConfig& config = {});

namespace detail {
//! One segment smoothed with one window, without collision checks, ending at `end` (null: the
//! segment's own end). No points when the shooting does not converge or the curvature exceeds
//! the vehicle's. Exposed so that tests can prove the filter and the shooting on known curves.
SmoothedSegment smooth_segment(const std::vector<PathPoint>& segment, double window_m,
                               double step_m, const VehicleParams& vehicle,
                               const Pose* end = nullptr);
//! The planner's segment as it is: its points, arc lengths and curvature from its poses.
SmoothedSegment keep_segment(const std::vector<PathPoint>& segment, const VehicleParams& vehicle);
}  // namespace detail

}  // namespace parkbench::trajectory
