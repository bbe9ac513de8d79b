#pragma once
// Module planners in one include: the search planners: Hybrid A*, primitive A*, OMPL.
#include "parkbench/planners/holonomic_heuristic.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/ompl_planner.hpp"
#include "parkbench/planners/planner.hpp"
#include "parkbench/planners/primitive_search.hpp"
