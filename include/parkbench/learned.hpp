#pragma once
// Module learned in one include: planning with a learned policy: the RL planner, shield, goal shot,
// policy-guided search.
#include "parkbench/learned/goal_shot.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/learned/rl_planner_config.hpp"
#include "parkbench/learned/rl_search.hpp"
#include "parkbench/learned/safety_shield.hpp"
