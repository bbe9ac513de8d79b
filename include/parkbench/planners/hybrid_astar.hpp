#pragma once
// Hybrid A*: the paper's classical baseline (section 2.1, appendix E), a C++ port of
// PythonRobotics' PathPlanning/HybridAStar/hybrid_a_star.py with the same search structure:
// an (x, y, yaw) grid, constant-steer motion primitives forward and reverse, g-costs with
// switch-back / steering penalties, a weighted heuristic and Reeds-Shepp shots to the goal.
// preset("paper") is the port as the paper ran it (holonomic heuristic, a shot at every
// expansion); the default replaces the heuristic, which walls off tight slots, and spaces the
// shots out.
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/field_table.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/planners/planner.hpp"

namespace parkbench {

//! Which cost-to-go estimate orders the search.
enum class HybridHeuristic {
  //! PythonRobotics' holonomic-with-obstacles Dijkstra in cell units, H_COST-weighted; cells
  //! whose centre lies within the bubble radius (2.67 m for our car) of an obstacle are walled
  //! off, so in a tight slot only the goal cell has a value (the paper's setting).
  Holonomic,
  //! max(Reeds-Shepp length without obstacles, grid distance in metres), weighted by
  //! heuristic_cost; the grid blocks only cells within heuristic_robot_radius_m of an obstacle
  //! and gives blocked cells next to free ones a value, so the slot is never walled off.
  ReedsSheppGrid,
};
inline constexpr config::Choice<HybridHeuristic> kHybridHeuristicNames[] = {
    {"holonomic", HybridHeuristic::Holonomic},
    {"reeds_shepp_grid", HybridHeuristic::ReedsSheppGrid}};
//! Its name in kHybridHeuristicNames.
const char* to_string(HybridHeuristic heuristic);
//! A name of kHybridHeuristicNames; throws parkbench::Error naming the value otherwise.
HybridHeuristic hybrid_heuristic_from_string(const std::string& name);

//! Room for a car to follow the path (docs/trajectory.md): a path planned at full lock and
//! millimetres from the obstacles leaves a tracking controller nothing to correct with. With
//! headroom, Hybrid A* first searches with `steer_rad` less steering and `clearance_m` more
//! collision margin, in `share` of the budget; where that finds no path, it searches as
//! configured in the time left, so it parks wherever it parks in that time without headroom.
//! A target with less room than `clearance_m` (a logged slot whose outlines the loader cut 1 mm
//! around the car) would rule the headroom out: the search then aims at the pose nearest the
//! target, within `goal_shift_m` and `goal_turn_rad`, that has the room, or else at the one
//! with the most, and asks for the largest of the clearance, its half and its quarter that the
//! start and that goal leave (none: the steering headroom alone). Off (the default) while
//! `steer_rad` and `clearance_m` are 0.
struct HybridHeadroomConfig {
  double steer_rad{0.0};    //!< steering kept in reserve [rad], below the vehicle's limit
  double clearance_m{0.0};  //!< added to the collision margin [m]
  double share{0.5};        //!< of the budget for the search with headroom, in (0, 1]
  //! How far the search with headroom may end from the target [m] and [rad]: half the
  //! evaluator's default tolerance (0.2 m, 3 deg), so that a tracked drive ends well inside it.
  double goal_shift_m{0.1};
  double goal_turn_rad{deg_to_rad(1.5)};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.angle("steer_rad", self.steer_rad);
    v.field("clearance_m", self.clearance_m);
    v.field("share", self.share);
    v.field("goal_shift_m", self.goal_shift_m);
    v.angle("goal_turn_rad", self.goal_turn_rad);
  }
  bool enabled() const { return steer_rad > 0.0 || clearance_m > 0.0; }
};

//! Defaults: our configuration (faster and with shorter paths than the paper's on ParkBench,
//! see docs/planners.md). The paper's best configuration (appendix E, bold row) is
//! preset("paper"), and appendix E's "new values" are preset("paper_new").
struct HybridAStarConfig {
  double xy_resolution_m{0.5};                 //!< (x, y) cell edge of the search grid [m]
  double yaw_resolution_rad{deg_to_rad(5.0)};  //!< heading bin of the search grid [rad]
  double motion_resolution_m{1.0};             //!< arc length of one motion primitive [m]
  int n_steer{4};  //!< steering values linspace(-max, +max, n), plus 0 as in the original
  //! Sampling of motions and RS paths, and the collision-check step: the returned path is exactly
  //! the poses that were checked [m].
  double path_step_m{0.1};

  // Cost weights, names as in hybrid_a_star.py. Units: metres of driving (the paper's values are
  // PythonRobotics' unitless weights).
  double switch_back_cost{4.0};   //!< SB_COST, per forward <-> reverse change
  double back_cost{1.5};          //!< BACK_COST, factor on reverse length
  double steer_change_cost{0.5};  //!< STEER_CHANGE_COST, per rad of steering change
  double steer_cost{0.2};         //!< STEER_COST, per rad of steering
  double heuristic_cost{2.0};  //!< H_COST, weight on the heuristic (cells or metres, see heuristic)
  //! Also charge BACK_COST on reverse search motions (the original charges it on RS shots only).
  bool back_cost_on_motions{true};
  HybridHeuristic heuristic{HybridHeuristic::ReedsSheppGrid};  //!< cost-to-go estimate
  //! Search from the target towards the start (the original: from the start). The hard part of
  //! parking is the slot; searched from there, the Reeds-Shepp shot ends in the open aisle.
  bool search_from_goal{true};

  //! Analytic-expansion schedule: the Reeds-Shepp shot is tried at the start and then after every
  //! ceil(h / shot_spacing_m) expansions, h the grid distance to the goal in metres, so it is
  //! tried often near the goal and rarely far away (Dolgov et al. 2008). 0: at every expansion
  //! (the original) [m].
  double shot_spacing_m{2.0};
  //! The shot tries the cheapest this many Reeds-Shepp candidates (0: all, the original).
  int max_shot_candidates{0};

  //! Obstacles farther than this from the start are left out of the search [m] (appendix E: 25).
  //! The final path is checked against every obstacle whatever this is.
  double obstacle_radius_m{60.0};
  //! Robot radius of the heuristic's obstacle map [m]; < 0 means the original's bubble radius,
  //! hypot(L / 2, W / 2) of `vehicle`.
  double heuristic_robot_radius_m{0.8};
  //! Extra cells around the obstacles' box that the search may use (the original: 0).
  int grid_margin_cells{4};
  //! NoPath after this many expansions; 0: no limit. A count, unlike the time budget, gives the
  //! same verdict on every machine (the scene generator's solvability check uses it).
  int max_expansions{0};

  VehicleParams vehicle{};          //!< same footprint and steering limit as the environment
  CollisionConfig collision{};      //!< same collision checker settings as the environment
  HybridHeadroomConfig headroom{};  //!< a first search that leaves a tracker room (off)

  //! Throws parkbench::Error naming the first bad field and its value.
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("xy_resolution_m", self.xy_resolution_m);
    v.angle("yaw_resolution_rad", self.yaw_resolution_rad);
    v.field("motion_resolution_m", self.motion_resolution_m);
    v.field("n_steer", self.n_steer);
    v.field("path_step_m", self.path_step_m);
    v.field("switch_back_cost", self.switch_back_cost);
    v.field("back_cost", self.back_cost);
    v.field("steer_change_cost", self.steer_change_cost);
    v.field("steer_cost", self.steer_cost);
    v.field("heuristic_cost", self.heuristic_cost);
    v.field("back_cost_on_motions", self.back_cost_on_motions);
    v.choice("heuristic", self.heuristic, kHybridHeuristicNames);
    v.field("search_from_goal", self.search_from_goal);
    v.field("shot_spacing_m", self.shot_spacing_m);
    v.field("max_shot_candidates", self.max_shot_candidates);
    v.field("obstacle_radius_m", self.obstacle_radius_m);
    v.field("heuristic_robot_radius_m", self.heuristic_robot_radius_m);
    v.field("grid_margin_cells", self.grid_margin_cells);
    v.field("max_expansions", self.max_expansions);
    v.object("vehicle", self.vehicle);
    v.object("collision", self.collision);
    v.object("headroom", self.headroom);
  }

  void validate() const;
  //! Resolved heuristic robot radius [m].
  double heuristic_robot_radius() const;
  //! A named configuration: "default" (the above); "paper" (appendix E's best configuration with
  //! PythonRobotics' cost weights and heuristic, the paper's Table 1 row); "paper_new" (as
  //! "paper" with appendix E's "new values": switch-back 2.0, reverse 1.3, steer 0.2, steer
  //! change 0.1, heuristic 1.0); "headroom" (the default with 2 deg of steering and 5 cm of
  //! clearance as headroom, for paths a car tracks). Throws parkbench::Error on others.
  static HybridAStarConfig preset(const std::string& name);
  static std::vector<std::string> preset_names();
};

//! Search statistics of the last plan() call.
struct HybridAStarStats {
  std::size_t expansions{0};       //!< nodes popped and expanded
  std::size_t nodes{0};            //!< nodes created
  std::size_t rs_candidates{0};    //!< Reeds-Shepp candidates collision-checked
  std::size_t shots{0};            //!< analytic expansions tried
  std::size_t rejected_final{0};   //!< shots free in the search but colliding in the full scene
  int heuristic_cells{0};          //!< reachable cells of the holonomic heuristic
  std::size_t obstacle_points{0};  //!< obstacle points after the radius filter
  //! Headroom was on and its search found no path: the plan, if any, is without it.
  bool without_headroom{false};
  double headroom_clearance_m{0.0};   //!< the clearance the search with headroom asked for [m]
  double headroom_goal_shift_m{0.0};  //!< how far from the target it aimed [m]
};

class HybridAStar final : public Planner {
public:
  //! Validates the config (throws parkbench::Error on a bad one).
  explicit HybridAStar(const HybridAStarConfig& config = {});

  std::string name() const override { return "hybrid_astar"; }
  //! Success: path from start to the exact target (with headroom: to a pose within
  //! headroom.goal_shift_m and goal_turn_rad of it), sampled <= path_step_m, every pose checked
  //! free against ALL the scenario's obstacles (as the evaluation checks it). NoPath: open list
  //! exhausted. Timeout: options.time_budget_s passed. StartInCollision, InvalidInput as named.
  PlanResult plan(const Scenario& scenario, const PlanOptions& options) override;

  const HybridAStarConfig& config() const { return config_; }
  const HybridAStarStats& last_stats() const { return stats_; }

private:
  //! One search to `target` (the scenario's, or the headroom's aim) with `config` (config_ or
  //! its headroom variant), its deadline t0 + budget.
  PlanResult search(const Scenario& scenario, const Pose& target, const PlanOptions& options,
                    const HybridAStarConfig& config, std::chrono::steady_clock::time_point t0);

  HybridAStarConfig config_;
  HybridAStarStats stats_{};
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
//! Does any pose of rs::interpolate(path, start, radius, step_m) collide in `checker`? The
//! analytic expansion's test, so that every goal shot of this kind judges alike.
bool rs_collides(const rs::Path& path, const Pose& start, double radius, double step_m,
                 const CollisionChecker& checker);
}  // namespace detail

}  // namespace parkbench
