#include "parkbench/trajectory/speed_profile.hpp"

#include <algorithm>
#include <cmath>

#include "parkbench/core/detail/require.hpp"

namespace parkbench::trajectory {

namespace {
//! The state after `duration` of constant `jerk` from `from` (exact: cubic in time).
ProfileSample advance(const ProfileSample& from, double jerk, double duration) {
  const double t = duration;
  return {from.s_m + from.v_mps * t + 0.5 * from.a_mps2 * t * t + jerk * t * t * t / 6.0,
          from.v_mps + from.a_mps2 * t + 0.5 * jerk * t * t, from.a_mps2 + jerk * t};
}
}  // namespace

SpeedProfile::SpeedProfile(double length_m, double max_speed_mps, double max_accel_mps2,
                           double max_jerk_mps3) {
  const char* owner = "SpeedProfile";
  parkbench::detail::require(std::isfinite(length_m) && length_m >= 0.0, owner, "length_m",
                             length_m, "must be finite and >= 0");
  parkbench::detail::require_positive(owner, "max_speed_mps", max_speed_mps);
  parkbench::detail::require_positive(owner, "max_accel_mps2", max_accel_mps2);
  parkbench::detail::require_positive(owner, "max_jerk_mps3", max_jerk_mps3);
  length_ = length_m;
  if (length_m == 0.0) return;
  const double a = max_accel_mps2, j = max_jerk_mps3;
  // Speeding up from rest to v takes Ta with jerk phases Tj (sec. 3.4 with v0 = v1 = 0),
  // at a mean speed of v / 2 by symmetry, so a rest-to-rest move without cruise covers v * Ta.
  auto accel_time = [&](double v) {
    const double tj = std::min(a / j, std::sqrt(v / j));
    return tj < a / j ? 2.0 * tj : v / a + tj;
  };
  double v = max_speed_mps;
  if (v * accel_time(v) > length_m) {
    // The peak speed of a move without cruise: v^2 / a + v a / j = L while v >= a^2 / j (the
    // acceleration reaches its limit), else 2 v^1.5 / sqrt(j) = L.
    v = 0.5 * (-a * a / j + std::sqrt(a * a * a * a / (j * j) + 4.0 * a * length_m));
    if (v < a * a / j) v = std::cbrt(0.25 * length_m * length_m * j);
  }
  peak_speed_ = v;
  const double ta = accel_time(v);
  const double tj = std::min(a / j, std::sqrt(v / j));
  const double cruise = std::max(0.0, (length_m - v * ta) / v);
  const double hold = std::max(0.0, ta - 2.0 * tj);
  const double durations[7] = {tj, hold, tj, cruise, tj, hold, tj};
  const double jerks[7] = {j, 0.0, -j, 0.0, -j, 0.0, j};
  ProfileSample state{};
  for (int k = 0; k < 7; ++k) {
    phases_[k] = {durations[k], jerks[k], state};
    state = advance(state, jerks[k], durations[k]);
    duration_ += durations[k];
  }
}

ProfileSample SpeedProfile::at(double t_s) const {
  if (!(t_s > 0.0)) return {};
  if (t_s >= duration_) return {length_, 0.0, 0.0};
  double t = t_s;
  for (const Phase& phase : phases_) {
    if (t <= phase.duration_s) {
      ProfileSample out = advance(phase.start, phase.jerk_mps3, t);
      out.s_m = std::clamp(out.s_m, 0.0, length_);
      out.v_mps = std::max(0.0, out.v_mps);
      return out;
    }
    t -= phase.duration_s;
  }
  return {length_, 0.0, 0.0};
}

}  // namespace parkbench::trajectory
