#pragma once
// Judging the driven path instead of the planned one: a plan is smoothed, timed, tracked in
// closed loop, and the path the car drove is scored with the evaluator's own check
// (score::evaluate_case: goal tolerance, no collision against all obstacles).
#include <cstddef>
#include <string>
#include <vector>

#include "parkbench/core/plan_result.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/score/metrics.hpp"
#include "parkbench/trajectory/motion_limits.hpp"
#include "parkbench/trajectory/smoother.hpp"
#include "parkbench/trajectory/tracker.hpp"
#include "parkbench/trajectory/trajectory.hpp"

namespace parkbench::trajectory {

//! Everything between a plan and its drive.
struct TrackingOptions {
  SmootherConfig smoother{};      //!< how the plan is smoothed
  MotionLimits limits{};          //!< the trajectory's and the tracked car's limits
  TrajectoryConfig trajectory{};  //!< sampling and stops
  TrackerConfig tracker{};        //!< the closed loop
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.object("smoother", self.smoother);
    v.object("limits", self.limits);
    v.object("trajectory", self.trajectory);
    v.object("tracker", self.tracker);
  }
  //! Throws parkbench::Error naming the first bad field of any of them.
  void validate() const;
};

//! One case, tracked.
struct TrackedCase {
  std::string scenario;              //!< scenario name
  bool planned{false};               //!< the plan itself succeeded (only those are tracked)
  score::CaseMetrics driven{};       //!< the evaluator's metrics of the driven path
  bool smoothed_collides{false};     //!< a smoothed pose touches an obstacle (margin 0)
  std::size_t segments{0};           //!< pieces driven without stopping (SmoothedPath::segments)
  std::size_t kept_segments{0};      //!< pieces that could not be smoothed clear: the plan's kept
  bool on_target{false};             //!< the trajectory ends on the target (SmoothedPath)
  bool within_limits{false};         //!< the trajectory keeps the motion limits
  double max_lateral_error_m{0.0};   //!< the rear axle's largest distance from the path [m]
  double mean_lateral_error_m{0.0};  //!< over the simulation's steps [m]
  double trajectory_s{0.0};          //!< the trajectory's duration [s]
  double manoeuvre_s{0.0};           //!< the tracked car's time to rest at the end [s]
  Trajectory trajectory;             //!< what the car was asked to drive (empty when not planned)
  bool settled{false};               //!< the car came to rest in time (TrackResult::settled)
  bool success() const { return planned && driven.success; }
};

//! Smooths, times and tracks `plan` and judges the drive in `scenario`, against all its
//! obstacles with `criteria` (the evaluation's). A failed plan is not tracked (planned false).
TrackedCase track_case(const Scenario& scenario, const PlanResult& plan,
                       const score::SuccessCriteria& criteria, const TrackingOptions& options = {});

//! The tracked row: over the planned successes.
struct TrackSummary {
  std::size_t n{0};                           //!< cases
  std::size_t planned{0};                     //!< planned successes
  std::size_t tracked{0};                     //!< of those, successes when tracked
  std::size_t smoothed_collisions{0};         //!< planned successes whose smoothed path collides
  std::size_t kept_segments{0}, segments{0};  //!< kept pieces, all pieces
  std::size_t outside_limits{0};              //!< trajectories that break a motion limit
  double max_lateral_error_m{0.0};            //!< the largest over the planned successes [m]
  double mean_lateral_error_m{0.0};           //!< mean of the cases' means [m]
  double mean_manoeuvre_s{0.0};               //!< over tracked successes
  //! tracked / planned in [0, 1] (0 when nothing was planned).
  double tracked_rate() const;
};
TrackSummary summarize_tracking(const std::vector<TrackedCase>& cases);

//! Every planned success of `report` tracked (`scenarios[i]` is the scene of report.cases[i]),
//! on `threads` threads; the result is in case order and independent of the thread count.
std::vector<TrackedCase> track_report(const std::vector<Scenario>& scenarios,
                                      const eval::EvalReport& report,
                                      const score::SuccessCriteria& criteria,
                                      const TrackingOptions& options, int threads = 1);

//! The table column "Tracked": "tracked/planned (rate %)" and the lateral error, e.g.
//! "50/51 (98.0 %), 0.04 m".
std::string track_column(const TrackSummary& summary);
//! A Markdown table, a row per (label, summary): Tracked (%), Max lat. (m), Mean lat. (m),
//! Manoeuvre (s), Smoothed coll., Kept seg., Limits ok.
std::string format_track_table(const std::vector<std::pair<std::string, TrackSummary>>& rows,
                               const std::string& first_column = "Method");
//! The planned successes that failed when tracked, one line each with why: "collides", "misses
//! the goal (0.21 m, 1.2 deg)", "still moving"; "" when there is none.
std::string format_track_failures(const std::vector<TrackedCase>& cases);
//! {"n","planned","tracked","tracked_rate","max_lateral_error_m","mean_lateral_error_m",
//!  "mean_manoeuvre_s","smoothed_collisions","kept_segments","segments","outside_limits",
//!  "cases":[{"scenario","planned","success","reached","collision_free","max_lateral_error_m",
//!  "mean_lateral_error_m","manoeuvre_s","trajectory_s","kept_segments","on_target",
//!  "within_limits","final_position_error_m","final_heading_error_deg"}]}
std::string tracking_to_json(const TrackSummary& summary, const std::vector<TrackedCase>& cases);

}  // namespace parkbench::trajectory
