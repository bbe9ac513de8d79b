#pragma once
// Planar pose of the rear-axle centre and angle helpers.
#include <cmath>

namespace parkbench {

inline constexpr double kPi = 3.14159265358979323846;

constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

//! Wraps an angle into [-pi, pi].
inline double normalize_angle(double angle_rad) {
  if (angle_rad >= -kPi && angle_rad <= kPi) return angle_rad;
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

//! Signed smallest difference a - b, in [-pi, pi].
inline double angle_diff(double a_rad, double b_rad) { return normalize_angle(a_rad - b_rad); }

//! 2D point in metres (world or ego frame, as the variable name says).
struct Point2 {
  double x{0.0};  //!< [m]
  double y{0.0};  //!< [m]
};

//! Pose of the rear-axle centre in the world frame; +x forward, +y left of the vehicle.
struct Pose {
  double x{0.0};            //!< [m]
  double y{0.0};            //!< [m]
  double heading_rad{0.0};  //!< [rad] in [-pi, pi]
};

inline bool is_finite(const Point2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

inline bool is_finite(const Pose& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.heading_rad);
}

//! Expresses a world point in the frame of `frame` (origin at its rear axle, x along heading).
inline Point2 to_local(const Pose& frame, const Point2& world) {
  const double c = std::cos(frame.heading_rad), s = std::sin(frame.heading_rad);
  const double dx = world.x - frame.x, dy = world.y - frame.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

//! Expresses a point given in the frame of `frame` in the world frame.
inline Point2 to_world(const Pose& frame, const Point2& local) {
  const double c = std::cos(frame.heading_rad), s = std::sin(frame.heading_rad);
  return {frame.x + c * local.x - s * local.y, frame.y + s * local.x + c * local.y};
}

}  // namespace parkbench
