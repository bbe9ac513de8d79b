// The bounds of RlSearchConfig, each field checked once with a message naming it, and its
// presets, which are data.
#include <cmath>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/config_presets.hpp"
#include "parkbench/learned/rl_search.hpp"

namespace parkbench {
namespace {
constexpr io::ConfigPreset kSearchPresets[] = {
    {"default", "{}"},
    // Of 0, 3 and 5 cm, 3 cm tracked the most planned successes on validation scenes and kept
    // every one of them (docs/trajectory.md, "rl_search").
    {"clearance", R"({"clearance_m": 0.03})"},
};
}  // namespace

std::vector<std::string> RlSearchConfig::preset_names() { return io::preset_names(kSearchPresets); }

RlSearchConfig RlSearchConfig::preset(const std::string& name) {
  return io::apply_preset<RlSearchConfig>(kSearchPresets, name, "RlSearchConfig");
}

void RlSearchConfig::validate() const {
  using detail::require;
  const char* owner = "RlSearchConfig";
  if (policy.empty())
    throw Error("RlSearchConfig.policy is empty: give the policy file (\"policy\": PATH)");
  require(max_steps > 0, owner, "max_steps", max_steps, "must be > 0");
  require(children >= 1 && children <= 64, owner, "children", children, "must be in [1, 64]");
  require(std::isfinite(prior_weight) && prior_weight >= 0.0, owner, "prior_weight", prior_weight,
          "must be finite and >= 0");
  require(std::isfinite(value_weight) && value_weight >= 0.0, owner, "value_weight", value_weight,
          "must be finite and >= 0");
  require(clearance_m >= 0.0 && clearance_m <= 1.0, owner, "clearance_m", clearance_m,
          "must be in [0, 1]");
  require(std::isfinite(pivot_weight) && pivot_weight >= 0.0, owner, "pivot_weight", pivot_weight,
          "must be finite and >= 0");
  require(batch >= 1 && batch <= 256, owner, "batch", batch, "must be in [1, 256]");
  require(std::isfinite(xy_resolution_m) && xy_resolution_m >= 0.01 && xy_resolution_m <= 5.0,
          owner, "xy_resolution_m", xy_resolution_m, "must be in [0.01, 5]");
  require(
      std::isfinite(yaw_resolution_deg) && yaw_resolution_deg >= 0.1 && yaw_resolution_deg <= 90.0,
      owner, "yaw_resolution_deg", yaw_resolution_deg, "must be in [0.1, 90]");
  goal_shot.validate();
  require(std::isfinite(shot_spacing_m) && shot_spacing_m >= 0.0, owner, "shot_spacing_m",
          shot_spacing_m, "must be finite and >= 0");
  require(max_expansions >= 1, owner, "max_expansions", max_expansions, "must be >= 1");
  search_fallback.validate();
}

}  // namespace parkbench
