// Per-scene measurements for comparing generated scenes with ParkBench.
#include "parkbench/generator/scene_stats.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace parkbench::generator {

namespace {
constexpr double kSideRange_m = 6.0;
constexpr double kAheadRange_m = 20.0;

//! Free distance straight ahead of the front bumper of the car at `pose`, within its width, up
//! to kAheadRange_m; NaN when nothing lies there.
double free_ahead_of(const Pose& pose, const std::vector<Point2>& points, const VehicleParams& v) {
  const double c = std::cos(pose.heading_rad), sn = std::sin(pose.heading_rad);
  double ahead = kAheadRange_m;
  for (const Point2& p : points) {
    const double dx = p.x - pose.x, dy = p.y - pose.y;
    const double x = c * dx + sn * dy, y = -sn * dx + c * dy;
    if (std::abs(y) <= 0.5 * v.width && x > v.front_overhang)
      ahead = std::min(ahead, x - v.front_overhang);
  }
  return ahead < kAheadRange_m ? ahead : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

SceneStats measure_scene(const Scenario& scene, const VehicleParams& v) {
  SceneStats s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Pose& t = scene.target;
  const double c = std::cos(t.heading_rad), sn = std::sin(t.heading_rad);
  double left = kSideRange_m, right = kSideRange_m;
  for (const Point2& p : scene.obstacle_points) {
    const double dx = p.x - t.x, dy = p.y - t.y;
    const double x = c * dx + sn * dy, y = -sn * dx + c * dy;
    if (x >= -v.rear_overhang && x <= v.front_overhang) {
      if (y > 0.0) left = std::min(left, y);
      if (y < 0.0) right = std::min(right, -y);
    }
  }
  s.slot_width_m = (left < kSideRange_m && right < kSideRange_m) ? left + right : nan;
  s.free_ahead_m = free_ahead_of(t, scene.obstacle_points, v);
  const double dx = scene.start.x - t.x, dy = scene.start.y - t.y;
  s.start_distance_m = std::hypot(dx, dy);
  s.heading_change_deg = std::abs(rad_to_deg(angle_diff(scene.start.heading_rad, t.heading_rad)));
  s.start_ahead_m = c * dx + sn * dy;
  s.start_lateral_m = std::abs(-sn * dx + c * dy);
  s.points = static_cast<double>(scene.obstacle_points.size());
  s.start_free_ahead_m = free_ahead_of(scene.start, scene.obstacle_points, v);
  return s;
}

const std::vector<std::string>& scene_stat_names() {
  static const std::vector<std::string> names = {
      "slot_width_m",  "free_ahead_m",    "start_distance_m", "heading_change_deg",
      "start_ahead_m", "start_lateral_m", "points",           "start_free_ahead_m"};
  return names;
}

double scene_stat(const SceneStats& s, std::size_t field) {
  switch (field) {
    case 0:
      return s.slot_width_m;
    case 1:
      return s.free_ahead_m;
    case 2:
      return s.start_distance_m;
    case 3:
      return s.heading_change_deg;
    case 4:
      return s.start_ahead_m;
    case 5:
      return s.start_lateral_m;
    case 6:
      return s.points;
    case 7:
      return s.start_free_ahead_m;
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace parkbench::generator
