// validate() of the env's config structs, and Outcome names.
#include <cmath>
#include <string>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/env/parking_env.hpp"

namespace parkbench {
namespace {

using ::parkbench::detail::require;
void require_finite(const char* owner, const char* field, double value) {
  require(std::isfinite(value), owner, field, value, "must be finite");
}
void require_positive(const char* owner, const char* field, double value) {
  require(std::isfinite(value) && value > 0.0, owner, field, value, "must be finite and > 0");
}
void require_non_negative(const char* owner, const char* field, double value) {
  require(std::isfinite(value) && value >= 0.0, owner, field, value, "must be finite and >= 0");
}

//! An observation of more points than this is almost surely a typo (and a huge network input).
constexpr int kMaxObservedPoints = 4096;

}  // namespace

void RewardConfig::validate() const {
  const char* owner = "RewardConfig";
  require_finite(owner, "goal", goal);
  require_finite(owner, "collision", collision);
  require_finite(owner, "out_of_bounds", out_of_bounds);
  require_finite(owner, "direction_change", direction_change);
  require_finite(owner, "idle", idle);
  require_finite(owner, "time", time);
}

void ObservationConfig::validate() const {
  const char* owner = "ObservationConfig";
  require(max_points >= 1 && max_points <= kMaxObservedPoints, owner, "max_points", max_points,
          "must be in [1, 4096]");
  require_positive(owner, "sensing_range_m", sensing_range_m);
}

void EnvConfig::validate() const {
  vehicle.validate();
  actions.validate();
  reward.validate();
  observation.validate();
  collision.validate();
  const char* owner = "EnvConfig";
  require_positive(owner, "goal_position_tol_m", goal_position_tol_m);
  require(std::isfinite(goal_heading_tol_rad) && goal_heading_tol_rad > 0.0 &&
              goal_heading_tol_rad <= kPi,
          owner, "goal_heading_tol_rad", goal_heading_tol_rad, "must be in (0, pi]");
  require(max_episode_steps >= 1, owner, "max_episode_steps", max_episode_steps, "must be >= 1");
  require_non_negative(owner, "bounds_margin_m", bounds_margin_m);
  require(config::is_named(action_mask, kActionMaskNames), owner, "action_mask",
          static_cast<int>(action_mask), "must be one of " + config::names_list(kActionMaskNames));
  require(!observation.action_mask_features || action_mask != ActionMaskKind::Off, owner,
          "observation.action_mask_features", 1, "needs action_mask exact or lookahead");
}

const char* to_string(Outcome outcome) { return config::name_of(outcome, kOutcomeNames); }

}  // namespace parkbench
