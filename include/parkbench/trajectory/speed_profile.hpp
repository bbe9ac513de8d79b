#pragma once
// The speed along one piece of a path: from standstill to standstill over its length, with speed,
// acceleration and jerk limits. The jerk-limited "double S" profile of Biagiotti & Melchiorri,
// "Trajectory Planning for Automatic Machines and Robots" (2008), sec. 3.4, for zero initial and
// final speed and acceleration: seven phases of constant jerk (+J, 0, -J, cruise, -J, 0, +J),
// shortened symmetrically when the segment is too short to reach the cruise speed (the peak
// speed then solves v^2 / A + v A / J = L, or 2 v^1.5 / sqrt(J) = L below v = A^2 / J).
#include <array>

namespace parkbench::trajectory {

//! Position, speed and acceleration at one time of a profile (all along the direction of travel,
//! so never negative speed).
struct ProfileSample {
  double s_m{0.0};
  double v_mps{0.0};
  double a_mps2{0.0};
};

class SpeedProfile {
public:
  SpeedProfile() = default;
  //! Covers `length_m` from rest to rest with |v| <= max_speed, |a| <= max_accel and
  //! |jerk| <= max_jerk. Throws parkbench::Error if a limit is not finite and > 0 or the length
  //! is negative or not finite; a zero length gives the zero-duration profile.
  SpeedProfile(double length_m, double max_speed_mps, double max_accel_mps2, double max_jerk_mps3);

  double duration_s() const { return duration_; }
  double length_m() const { return length_; }
  //! The speed actually reached: max_speed, or less on a short segment [m/s].
  double peak_speed_mps() const { return peak_speed_; }
  //! Closed form at time t, clamped to [0, duration] (rest at both ends).
  ProfileSample at(double t_s) const;

private:
  struct Phase {
    double duration_s{0.0}, jerk_mps3{0.0};
    ProfileSample start{};
  };
  std::array<Phase, 7> phases_{};
  double duration_{0.0}, length_{0.0}, peak_speed_{0.0};
};

}  // namespace parkbench::trajectory
