#pragma once
// The four metrics of the paper's evaluation (section 4, "Metrics"), computed identically for
// every planner: success, planning time, travel distance and pivot points.
#include <cstddef>
#include <string>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/plan_result.hpp"
#include "parkbench/core/vehicle.hpp"

namespace parkbench::score {

//! When a path counts as a success: it ends at the target within the environment's goal
//! tolerances (geometric centre and heading) and no pose on it collides.
struct SuccessCriteria {
  double position_tol_m{0.2};               //!< geometric-centre distance [m]
  double heading_tol_rad{deg_to_rad(3.0)};  //!< heading difference [rad]
  VehicleParams vehicle{};                  //!< footprint for the centre and the checks
  CollisionConfig collision{};              //!< collision checker settings
  void validate() const;
};

//! Sum of the Euclidean distances between consecutive rear-axle positions [m].
double path_length(const std::vector<PathPoint>& path);
//! Forward <-> reverse changes between consecutive path points.
int count_pivots(const std::vector<PathPoint>& path);
//! Geometric-centre distance between two rear-axle poses [m].
double center_distance(const Pose& a, const Pose& b, const VehicleParams& vehicle);
//! Does `final` lie within the tolerances of `target`?
bool reaches_target(const Pose& final_pose, const Pose& target, const SuccessCriteria& criteria);
//! Index of the first path point whose footprint collides, or path.size() if none does.
std::size_t first_collision(const std::vector<PathPoint>& path, const CollisionChecker& checker);

//! The metrics of one planned case.
struct CaseMetrics {
  PlanStatus status{PlanStatus::NoPath};
  bool success{false};                  //!< reached the target and collision-free
  bool reached{false};                  //!< final pose within tolerance
  bool collision_free{false};           //!< no path point collides (false for an empty path)
  double time_s{0.0};                   //!< planning wall time [s]
  double distance_m{0.0};               //!< path_length [m]
  int pivots{0};                        //!< count_pivots
  double final_position_error_m{0.0};   //!< geometric-centre distance at the end [m]
  double final_heading_error_rad{0.0};  //!< |heading error| at the end [rad]
};

//! Scores one plan. `all_obstacles` must hold ALL of the scenario's obstacles (not a planner's
//! subset), so that every planner is judged against the same world. `time_s` is the measured
//! planning time of the case. An empty path is never a success.
CaseMetrics evaluate_case(const Scenario& scenario, const PlanResult& result, double time_s,
                          const CollisionChecker& all_obstacles, const SuccessCriteria& criteria);

//! The table row of the paper: success over all cases, the rest averaged over successes.
struct Summary {
  std::size_t n{0};  //!< cases
  std::size_t successes{0};
  double success_rate{0.0};     //!< successes / n, in [0, 1]
  double mean_time_s{0.0};      //!< over successful cases (0 if none)
  double mean_distance_m{0.0};  //!< over successful cases
  double mean_pivots{0.0};      //!< over successful cases
};
Summary summarize(const std::vector<CaseMetrics>& cases);

}  // namespace parkbench::score
