#include "parkbench/trajectory/motion_limits.hpp"

#include "parkbench/core/detail/require.hpp"

namespace parkbench::trajectory {

MotionLimits MotionLimits::tpcap() {
  MotionLimits limits;
  limits.max_speed_mps = 2.5;
  limits.max_accel_mps2 = 1.0;
  limits.max_steer_rate_radps = 0.5;
  return limits;
}

void MotionLimits::validate() const {
  const char* owner = "MotionLimits";
  parkbench::detail::require_positive(owner, "max_speed_mps", max_speed_mps);
  parkbench::detail::require_positive(owner, "max_accel_mps2", max_accel_mps2);
  parkbench::detail::require_positive(owner, "max_jerk_mps3", max_jerk_mps3);
  parkbench::detail::require_positive(owner, "max_steer_rate_radps", max_steer_rate_radps);
  parkbench::detail::require_positive(owner, "max_lateral_accel_mps2", max_lateral_accel_mps2);
}

}  // namespace parkbench::trajectory
