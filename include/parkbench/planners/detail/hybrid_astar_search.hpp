#pragma once
// One search of HybridAStar::plan (src/planners/hybrid_astar_search.cpp), from the start or from
// the goal; plan() prepares what both directions share and runs one or both.
#include <chrono>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/plan_result.hpp"
#include "parkbench/planners/holonomic_heuristic.hpp"
#include "parkbench/planners/hybrid_astar.hpp"

namespace parkbench::detail {

//! What both search directions of one plan share: the obstacles, the grid and the clock.
struct HybridSearchSetup {
  const HybridAStarConfig& config;
  const CollisionChecker& checker;    //!< the obstacles within obstacle_radius_m (the search's)
  const CollisionChecker& judge;      //!< every obstacle (the evaluation's)
  const GridBox& box;                 //!< the search grid
  const std::vector<Point2>& points;  //!< obstacle points of the holonomic heuristic
  Pose start, goal;                   //!< headings normalised
  std::chrono::steady_clock::time_point t0;        //!< when the plan began
  std::chrono::steady_clock::time_point deadline;  //!< when its time budget runs out
  double time_budget_s;                            //!< for the messages [s]
};

//! One Hybrid A* search from the start, or with `from_goal` from the goal (the path found is
//! then driven backwards, and returned as driven from the start). `stats` and `expanded` (the
//! expanded nodes' positions, for pictures) accumulate over the searches of one plan.
PlanResult hybrid_astar_search(const HybridSearchSetup& setup, bool from_goal,
                               HybridAStarStats& stats, std::vector<Point2>& expanded);

}  // namespace parkbench::detail
