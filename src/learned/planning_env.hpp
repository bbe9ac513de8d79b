#pragma once
// The env config the policy planners (RlPlanner, RlSearch) drive a policy in.
#include <string>

#include "parkbench/env/env_config.hpp"
#include "parkbench/rl/checkpoint.hpp"

namespace parkbench::detail {

//! The policy's own env config (observation, actions, vehicle) with the planner's step limit,
//! action mask and extra clearance (added to the collision margin) [m]. Throws parkbench::Error
//! naming `owner` (the planner's config) when the mask is off but the policy observes it.
EnvConfig planning_env_config(const rl::Checkpoint& policy, int max_steps, ActionMaskKind mask,
                              double clearance_m, const std::string& owner);

}  // namespace parkbench::detail
