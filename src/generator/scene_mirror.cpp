// Reflection of a scene across its target's axis.
#include "parkbench/generator/scene_mirror.hpp"

#include <cmath>

namespace parkbench::generator {

Scenario mirror_scene(const Scenario& scene) {
  const Pose& t = scene.target;
  const double ux = std::cos(t.heading_rad), uy = std::sin(t.heading_rad);
  // p' = t + 2 ((p - t) . u) u - (p - t): the reflection across the line through t along u.
  auto reflect = [&](const Point2& p) {
    const double dx = p.x - t.x, dy = p.y - t.y;
    const double along = dx * ux + dy * uy;
    return Point2{t.x + 2.0 * along * ux - dx, t.y + 2.0 * along * uy - dy};
  };
  Scenario out;
  out.name = scene.name + "_mirror";
  out.source_path = scene.source_path;
  out.target = t;
  const Point2 start = reflect({scene.start.x, scene.start.y});
  out.start = {start.x, start.y, normalize_angle(2.0 * t.heading_rad - scene.start.heading_rad)};
  out.obstacles.reserve(scene.obstacles.size());
  for (const Polyline& line : scene.obstacles) {
    Polyline reflected;
    reflected.nodes.reserve(line.nodes.size());
    for (const Point2& p : line.nodes) reflected.nodes.push_back(reflect(p));
    out.obstacles.push_back(std::move(reflected));
  }
  out.obstacle_points.reserve(scene.obstacle_points.size());
  for (const Point2& p : scene.obstacle_points) out.obstacle_points.push_back(reflect(p));
  out.dropped_outliers = scene.dropped_outliers;
  return out;
}

}  // namespace parkbench::generator
