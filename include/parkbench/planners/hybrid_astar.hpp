#pragma once
// Hybrid A*: the paper's classical baseline (section 2.1, appendix E), a C++ port of
// PythonRobotics' PathPlanning/HybridAStar/hybrid_a_star.py with the same search structure:
// an (x, y, yaw) grid, constant-steer motion primitives forward and reverse, g-costs with
// switch-back / steering penalties, a holonomic-with-obstacles heuristic weighted by H_COST, and a
// Reeds-Shepp shot to the goal at every expansion.
#include <cstddef>
#include <string>
#include <vector>

#include "parkbench/collision.hpp"
#include "parkbench/planners/planner.hpp"
#include "parkbench/vehicle.hpp"

namespace parkbench {

//! Defaults are the paper's best configuration (appendix E, bold row: xy 0.5 m, yaw 5 deg,
//! motion 1.0 m, 20 steering values) with PythonRobotics' default cost weights.
struct HybridAStarConfig {
  double xy_resolution_m {0.5};                  //!< (x, y) cell edge of the search grid [m]
  double yaw_resolution_rad {deg_to_rad(5.0)};   //!< heading bin of the search grid [rad]
  double motion_resolution_m {1.0};              //!< arc length of one motion primitive [m]
  int n_steer {20};  //!< steering values linspace(-max, +max, n), plus 0 as in the original
  double path_step_m {0.1};  //!< sampling of motions and RS paths; also the collision-check step [m]

  // Cost weights, names as in hybrid_a_star.py.
  double switch_back_cost {100.0};  //!< SB_COST, per forward <-> reverse change
  double back_cost {5.0};           //!< BACK_COST, factor on reverse length (RS shots only, as the original)
  double steer_change_cost {5.0};   //!< STEER_CHANGE_COST, per rad of steering change
  double steer_cost {1.0};          //!< STEER_COST, per rad of steering
  double heuristic_cost {5.0};      //!< H_COST, weight on the holonomic heuristic (cell units)
  //! Also charge BACK_COST on reverse search motions (the original charges it on RS shots only).
  bool back_cost_on_motions {false};

  //! Obstacles farther than this from the start are left out of the search [m] (appendix E).
  double obstacle_radius_m {25.0};
  //! Robot radius of the heuristic's obstacle map [m]; < 0 means the original's bubble radius,
  //! hypot(L / 2, W / 2) of `vehicle`.
  double heuristic_robot_radius_m {-1.0};
  //! Extra cells around the obstacles' box that the search may use (the original: 0).
  int grid_margin_cells {0};
  //! NoPath after this many expansions; 0: no limit. A count, unlike the time budget, gives the
  //! same verdict on every machine (the scene generator's solvability check uses it).
  int max_expansions {0};

  VehicleParams vehicle {};      //!< same footprint and steering limit as the environment
  CollisionConfig collision {};  //!< same collision checker settings as the environment

  //! Throws parkbench::Error naming the first bad field and its value.
  void validate() const;
  //! Resolved heuristic robot radius [m].
  double heuristic_robot_radius() const;
  //! A named configuration: "default" (the above) or "paper_new" (appendix E's "new values":
  //! switch-back 2.0, reverse 1.3, steer 0.2, steer change 0.1, heuristic 1.0). Throws on others.
  static HybridAStarConfig preset(const std::string& name);
  static std::vector<std::string> preset_names();
};

//! Search statistics of the last plan() call.
struct HybridAStarStats {
  std::size_t expansions {0};      //!< nodes popped and expanded
  std::size_t nodes {0};           //!< nodes created
  std::size_t rs_candidates {0};   //!< Reeds-Shepp candidates collision-checked
  int heuristic_cells {0};         //!< reachable cells of the holonomic heuristic
  std::size_t obstacle_points {0}; //!< obstacle points after the radius filter
};

class HybridAStar final : public Planner {
public:
  //! Validates the config (throws parkbench::Error on a bad one).
  explicit HybridAStar(const HybridAStarConfig& config = {});

  std::string name() const override { return "hybrid_astar"; }
  //! Success: path from start to the exact target, sampled <= path_step_m. NoPath: open list
  //! exhausted. Timeout: options.time_budget_s passed. StartInCollision, InvalidInput as named.
  PlanResult plan(const Scenario& scenario, const PlanOptions& options) override;

  const HybridAStarConfig& config() const { return config_; }
  const HybridAStarStats& last_stats() const { return stats_; }

private:
  HybridAStarConfig config_;
  HybridAStarStats stats_ {};
};

//! The obstacles the planner searches against: polylines clipped to, and points kept within,
//! `radius_m` of `center` (appendix E: "exclude obstacle points more than 25 m from the start").
Scenario filter_obstacles(const Scenario& scenario, const Point2& center, double radius_m);

namespace rs {
struct Path;
}

namespace detail {
//! calc_motion_inputs' steering values: linspace(-max, +max, n_steer), then 0 [rad].
std::vector<double> steering_values(const HybridAStarConfig& config);
//! calc_rs_path_cost: forward length + BACK_COST * reverse length + SB_COST per cusp +
//! STEER_COST * max_steer per curved segment + STEER_CHANGE_COST * |steering change| between
//! neighbouring segments.
double rs_path_cost(const rs::Path& path, const HybridAStarConfig& config);
}  // namespace detail

}  // namespace parkbench
