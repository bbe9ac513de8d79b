#pragma once
// Weighted A* over the environment's own eight primitive actions (appendix D), stepped with the
// same bicycle model, collision checker, bounds and goal test as ParkingEnv. Its answer is an
// action sequence that ParkingEnv replays to the goal step for step, which makes it the expert
// for demonstrations (rl/demonstrations.hpp). Hybrid A* cannot play that role: its Reeds-Shepp
// shots steer continuously, which the discrete primitives cannot reproduce.
#include <cstddef>
#include <string>
#include <vector>

#include "parkbench/env/parking_env.hpp"
#include "parkbench/planners/planner.hpp"

namespace parkbench {

struct PrimitiveSearchConfig {
  double xy_resolution_m{0.1};     //!< closed-set cell edge of the rear axle [m]
  double yaw_resolution_deg{2.0};  //!< closed-set heading bin [deg]
  int move_repeat{4};              //!< primitive steps per driving expansion (one h = 4 chunk)
  double step_cost{1.0};           //!< cost of one primitive step (the env's R_time) [steps]
  double reverse_factor{1.0};      //!< factor on the step cost of a reverse step
  double switch_cost{15.0};        //!< per forward <-> reverse change [steps]
  double heuristic_weight{1.5};    //!< weight on the heuristic (> 1: faster, less optimal)
  //! Cells of the holonomic heuristic whose centre lies this close to an obstacle are blocked;
  //! the rear axle is at least W / 2 = 1 m from every point outside the footprint [m].
  double heuristic_clearance_m{0.8};
  double heuristic_resolution_m{0.25};  //!< holonomic heuristic grid cell [m]
  int max_expansions{4'000'000};        //!< NoPath after this many expansions
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("xy_resolution_m", self.xy_resolution_m);
    v.field("yaw_resolution_deg", self.yaw_resolution_deg);
    v.field("move_repeat", self.move_repeat);
    v.field("step_cost", self.step_cost);
    v.field("reverse_factor", self.reverse_factor);
    v.field("switch_cost", self.switch_cost);
    v.field("heuristic_weight", self.heuristic_weight);
    v.field("heuristic_clearance_m", self.heuristic_clearance_m);
    v.field("heuristic_resolution_m", self.heuristic_resolution_m);
    v.field("max_expansions", self.max_expansions);
  }
  void validate() const;  //!< throws parkbench::Error naming the first bad field
};

struct PrimitiveSearchResult {
  PlanStatus status{PlanStatus::NoPath};
  std::vector<int> actions;  //!< primitive indices; the last one reaches the goal
  std::size_t expansions{0};
  double time_s{0.0};
  std::string message;
};

//! Searches from `start` (with `start_direction`, the sign of the last motion: +1, -1 or 0, which
//! decides whether the first move is a direction change) in `world` under `env`'s vehicle,
//! actions and goal tolerances. Never throws on bad input: a non-finite or colliding start returns
//! InvalidInput or StartInCollision. Deterministic.
PrimitiveSearchResult search_primitives(const World& world, const EnvConfig& env,
                                        const VehicleState& start, int start_direction,
                                        const PrimitiveSearchConfig& config, double time_budget_s);

//! The same search as a Planner ("primitive_astar"): plans from the scenario's logged start with
//! zero steering, and returns the replayed trajectory, one PathPoint per primitive step.
class PrimitiveAStar final : public Planner {
public:
  explicit PrimitiveAStar(const PrimitiveSearchConfig& config = {}, const EnvConfig& env = {});
  std::string name() const override { return "primitive_astar"; }
  PlanResult plan(const Scenario& scenario, const PlanOptions& options) override;
  const PrimitiveSearchConfig& config() const { return config_; }

private:
  PrimitiveSearchConfig config_;
  EnvConfig env_;
};

}  // namespace parkbench
