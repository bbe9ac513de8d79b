#include "planning_env.hpp"

#include "parkbench/core/error.hpp"

namespace parkbench::detail {

EnvConfig planning_env_config(const rl::Checkpoint& policy, int max_steps, ActionMaskKind mask,
                              double clearance_m, const std::string& owner) {
  EnvConfig env = policy.env;
  env.max_episode_steps = max_steps;
  env.action_mask = mask;
  env.collision.safety_margin_m += clearance_m;
  if (env.observation.action_mask_features && mask == ActionMaskKind::Off)
    throw Error(owner +
                ".action_mask = off: the policy observes the action mask "
                "(observation.action_mask_features), so it needs one (exact or lookahead)");
  return env;
}

}  // namespace parkbench::detail
