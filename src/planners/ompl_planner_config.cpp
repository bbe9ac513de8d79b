// OmplPlannerConfig validation (built with or without OMPL, so configs check the same in both).
#include <cmath>
#include <string>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/planners/ompl_planner.hpp"

namespace parkbench {
namespace {

//! The library's field check with this file's owner.
void require(bool ok, const char* field, double value, const std::string& reason) {
  ::parkbench::detail::require(ok, "OmplPlannerConfig", field, value, reason);
}

}  // namespace

const char* to_string(OmplAlgorithm algorithm) {
  return config::name_of(algorithm, kOmplAlgorithmNames);
}

OmplAlgorithm ompl_algorithm_from_string(const std::string& name) {
  return config::value_of(name, kOmplAlgorithmNames, "OmplPlannerConfig: algorithm");
}

void OmplPlannerConfig::validate() const {
  require(config::is_named(algorithm, kOmplAlgorithmNames), "algorithm",
          static_cast<int>(algorithm), "must be one of " + config::names_list(kOmplAlgorithmNames));
  require(std::isfinite(range_m) && range_m >= 0.0, "range_m", range_m,
          "must be finite and >= 0 (0: OMPL's default)");
  require(
      std::isfinite(motion_check_step_m) && motion_check_step_m > 0.0 && motion_check_step_m <= 0.1,
      "motion_check_step_m", motion_check_step_m,
      "must be in (0, 0.1] (paths are sampled at most 0.1 m apart)");
  require(std::isfinite(bounds_margin_m) && bounds_margin_m >= 0.0 && bounds_margin_m <= 1000.0,
          "bounds_margin_m", bounds_margin_m, "must be in [0, 1000]");
  require(std::isfinite(position_tol_m) && position_tol_m > 0.0, "position_tol_m", position_tol_m,
          "must be finite and > 0");
  require(std::isfinite(heading_tol_rad) && heading_tol_rad > 0.0 && heading_tol_rad < kPi,
          "heading_tol_rad", heading_tol_rad, "must be in (0, pi)");
  vehicle.validate();
  collision.validate();
}

}  // namespace parkbench
