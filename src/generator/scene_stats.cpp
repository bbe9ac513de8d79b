// Per-scene measurements for comparing generated scenes with ParkBench.
#include "parkbench/generator/scene_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "parkbench/core/clearance.hpp"

namespace parkbench::generator {

namespace {
constexpr double kSideRange_m = 6.0;
constexpr double kAheadRange_m = 20.0;
constexpr double kAcrossRange_m = 10.0;
constexpr double kSpacingRange_m = 1.0;

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
}

//! Free width across the car at `pose`: nearest point left plus right beside its length.
double free_across_of(const Pose& pose, const std::vector<Point2>& points, const VehicleParams& v,
                      double range_m) {
  const double c = std::cos(pose.heading_rad), sn = std::sin(pose.heading_rad);
  double left = range_m, right = range_m;
  for (const Point2& p : points) {
    const double dx = p.x - pose.x, dy = p.y - pose.y;
    const double x = c * dx + sn * dy, y = -sn * dx + c * dy;
    if (x >= -v.rear_overhang && x <= v.front_overhang) {
      if (y > 0.0) left = std::min(left, y);
      if (y < 0.0) right = std::min(right, -y);
    }
  }
  return (left < range_m && right < range_m) ? left + right
                                             : std::numeric_limits<double>::quiet_NaN();
}

//! Median nearest-neighbour distance (up to kSpacingRange_m), through a grid of 1 m cells, so
//! that a scene of 10,000 points costs milliseconds, not a brute-force pass.
double median_point_spacing(const std::vector<Point2>& points) {
  auto cell_of = [](double v) {
    return static_cast<std::int64_t>(std::floor(v / kSpacingRange_m));
  };
  auto key = [](std::int64_t cx, std::int64_t cy) {
    return (static_cast<std::uint64_t>(cx) << 32) ^
           (static_cast<std::uint64_t>(cy) & 0xffffffffULL);
  };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < points.size(); ++i)
    grid[key(cell_of(points[i].x), cell_of(points[i].y))].push_back(i);
  std::vector<double> nearest;
  nearest.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::int64_t cx = cell_of(points[i].x), cy = cell_of(points[i].y);
    double best = kSpacingRange_m;
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find(key(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (const std::size_t j : it->second)
          if (j != i)
            best = std::min(best, std::hypot(points[j].x - points[i].x, points[j].y - points[i].y));
      }
    if (best < kSpacingRange_m) nearest.push_back(best);
  }
  return median(std::move(nearest));
}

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
  s.slot_width_m = free_across_of(t, scene.obstacle_points, v, kSideRange_m);
  s.free_ahead_m = free_ahead_of(t, scene.obstacle_points, v);
  const double dx = scene.start.x - t.x, dy = scene.start.y - t.y;
  s.start_distance_m = std::hypot(dx, dy);
  s.heading_change_deg = std::abs(rad_to_deg(angle_diff(scene.start.heading_rad, t.heading_rad)));
  s.start_ahead_m = c * dx + sn * dy;
  s.start_lateral_m = std::abs(-sn * dx + c * dy);
  s.points = static_cast<double>(scene.obstacle_points.size());
  s.start_free_ahead_m = free_ahead_of(scene.start, scene.obstacle_points, v);
  s.start_free_across_m = free_across_of(scene.start, scene.obstacle_points, v, kAcrossRange_m);
  s.obstacles = static_cast<double>(scene.obstacles.size());
  std::vector<double> lengths;
  std::size_t closed = 0;
  for (const Polyline& line : scene.obstacles) {
    double length = 0.0;
    for (std::size_t i = 1; i < line.nodes.size(); ++i)
      length +=
          std::hypot(line.nodes[i].x - line.nodes[i - 1].x, line.nodes[i].y - line.nodes[i - 1].y);
    lengths.push_back(length);
    if (line.nodes.size() >= 3 && std::hypot(line.nodes.back().x - line.nodes.front().x,
                                             line.nodes.back().y - line.nodes.front().y) <= 0.01)
      ++closed;
  }
  s.outline_length_m = median(std::move(lengths));
  s.closed_share = scene.obstacles.empty()
                       ? nan
                       : static_cast<double>(closed) / static_cast<double>(scene.obstacles.size());
  s.point_spacing_m = median_point_spacing(scene.obstacle_points);
  s.target_clearance_m = footprint_clearance(scene, v, scene.target);
  s.start_clearance_m = footprint_clearance(scene, v, scene.start);
  return s;
}

const std::vector<std::string>& scene_stat_names() {
  static const std::vector<std::string> names = {
      "slot_width_m",        "free_ahead_m",       "start_distance_m", "heading_change_deg",
      "start_ahead_m",       "start_lateral_m",    "points",           "start_free_ahead_m",
      "start_free_across_m", "obstacles",          "outline_length_m", "closed_share",
      "point_spacing_m",     "target_clearance_m", "start_clearance_m"};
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
    case 8:
      return s.start_free_across_m;
    case 9:
      return s.obstacles;
    case 10:
      return s.outline_length_m;
    case 11:
      return s.closed_share;
    case 12:
      return s.point_spacing_m;
    case 13:
      return s.target_clearance_m;
    case 14:
      return s.start_clearance_m;
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace parkbench::generator
