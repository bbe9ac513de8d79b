#pragma once
// Paths of known shape for the trajectory tests: arcs and lines driven exactly (closed-form arcs
// of the rear axle), so that a test knows the curve every pose lies on.
#include <cmath>
#include <vector>

#include "parkbench/core/path_point.hpp"
#include "parkbench/core/vehicle.hpp"

namespace parkbench::test {

//! Appends `length` metres driven at `curvature` in `gear` from the path's last pose (or from
//! `start` when empty), a pose every `step` metres; the steering is the curvature's.
inline void drive_exact(std::vector<PathPoint>& path, double curvature, double length, int gear,
                        const Pose& start = {}, double step = 0.1) {
  const double wheelbase = VehicleParams{}.wheelbase;
  if (path.empty()) path.push_back({start, std::atan(wheelbase * curvature), gear});
  const Pose from = path.back().pose;
  const int n = static_cast<int>(std::lround(length / step));
  for (int i = 1; i <= n; ++i) {
    const double s = length * i / n;
    const double turn = gear * s * curvature;
    Pose p;
    if (std::abs(curvature) > 0.0) {
      p.x = from.x + (std::sin(from.heading_rad + turn) - std::sin(from.heading_rad)) / curvature;
      p.y = from.y - (std::cos(from.heading_rad + turn) - std::cos(from.heading_rad)) / curvature;
    } else {
      p.x = from.x + gear * s * std::cos(from.heading_rad);
      p.y = from.y + gear * s * std::sin(from.heading_rad);
    }
    p.heading_rad = normalize_angle(from.heading_rad + turn);
    path.push_back({p, std::atan(wheelbase * curvature), gear});
  }
}

}  // namespace parkbench::test
