// RlPlannerConfig: validation of each section, and the presets, which are data.
#include "parkbench/learned/rl_planner_config.hpp"

#include <cmath>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/config_presets.hpp"

namespace parkbench {
using detail::require;
namespace {

// With the goal shot the look-ahead no longer pays for itself (same successes and pivots on
// ParkBench, twice the time), so the shot presets check the chunk itself only. The shield
// presets run unmasked, as they were measured (docs/results.md): their shield already swaps a
// chunk that would crash for the most probable safe one.
constexpr io::ConfigPreset kPresets[] = {
    {"greedy", "{}"},                           // masked greedy
    {"unmasked", R"({"action_mask": "off"})"},  // the paper's planner
    {"shielded", R"({"action_mask": "off",
                     "shield": {"enabled": true, "lookahead": 1, "avoid_revisits": true}})"},
    {"shielded_shot",
     R"({"action_mask": "off", "shield": {"enabled": true}, "goal_shot": {"enabled": true}})"},
    {"retry", R"({"action_mask": "off", "shield": {"enabled": true}, "goal_shot": {"enabled": true},
                  "retry": {"rollouts": 8, "temperature": 0.5,
                            "selection": "best_if_greedy_fails", "stop_greedy_loops": true}})"},
    // Masked greedy 3 cm clear of everything, ending with Hybrid A*'s exact shot, for a plan a
    // tracker drives: of 0, 3, 5 and 10 cm, 3 cm gave the most tracked successes on validation
    // scenes, the shot, which ends on the target instead of at the tolerance's edge, more,
    // planning again without the clearance where none keeps it more still, with more planned
    // than the default, and a policy's own end driven again onto the target from up to 3 m
    // back two more (docs/trajectory.md).
    {"clearance", R"({"clearance_m": 0.03, "clearance_fallback": true,
                      "goal_shot": {"enabled": true, "exact": true, "finish_m": 3.0}})"},
};

}  // namespace

void RlShieldConfig::validate() const {
  const char* owner = "RlShieldConfig";
  require(std::isfinite(search.pivot_penalty) && search.pivot_penalty >= 0.0, owner,
          "pivot_penalty", search.pivot_penalty, "must be finite and >= 0");
  require(search.max_nodes >= 1, owner, "max_nodes", search.max_nodes, "must be >= 1");
  require(lookahead >= 0, owner, "lookahead", lookahead, "must be >= 0");
  require(candidates >= 1, owner, "candidates", candidates, "must be >= 1");
}

void RlGoalShotConfig::validate() const {
  if (enabled) shot.validate();
  require(std::isfinite(margin_m) && margin_m >= 0.0 && margin_m <= 1.0, "RlGoalShotConfig",
          "margin_m", margin_m, "must be in [0, 1]");
  require(std::isfinite(finish_m) && finish_m >= 0.0 && finish_m <= 50.0, "RlGoalShotConfig",
          "finish_m", finish_m, "must be in [0, 50]");
  require(finish_m == 0.0 || exact, "RlGoalShotConfig", "finish_m", finish_m,
          "needs exact: true (the end is driven again on the exact shot)");
}

void RetryConfig::validate() const {
  const char* owner = "RetryConfig";
  require(rollouts >= 1, owner, "rollouts", rollouts, "must be >= 1");
  require(std::isfinite(temperature) && temperature > 0.0, owner, "temperature", temperature,
          "must be finite and > 0");
  require(seed >= 0, owner, "seed", seed, "must be >= 0");
  require(max_steps >= 1, owner, "max_steps", max_steps, "must be >= 1");
}

void RlPlannerConfig::validate() const {
  if (policy.empty())
    throw Error("RlPlannerConfig.policy is empty: give the policy file (\"policy\": PATH)");
  require(max_steps > 0, "RlPlannerConfig", "max_steps", max_steps, "must be > 0");
  require(clearance_m >= 0.0 && clearance_m <= 1.0, "RlPlannerConfig", "clearance_m", clearance_m,
          "must be in [0, 1]");
  shield.validate();
  goal_shot.validate();
  retry.validate();
}

std::vector<std::string> RlPlannerConfig::preset_names() { return io::preset_names(kPresets); }

RlPlannerConfig RlPlannerConfig::preset(const std::string& name) {
  return io::apply_preset<RlPlannerConfig>(kPresets, name, "RlPlannerConfig");
}

}  // namespace parkbench
