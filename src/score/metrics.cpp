#include "parkbench/score/metrics.hpp"

#include <cmath>

#include "parkbench/core/error.hpp"

namespace parkbench::score {

void SuccessCriteria::validate() const {
  if (!(std::isfinite(position_tol_m) && position_tol_m > 0.0))
    throw Error(detail::field_message("SuccessCriteria", "position_tol_m", position_tol_m,
                                      "must be finite and > 0"));
  if (!(std::isfinite(heading_tol_rad) && heading_tol_rad > 0.0))
    throw Error(detail::field_message("SuccessCriteria", "heading_tol_rad", heading_tol_rad,
                                      "must be finite and > 0"));
  vehicle.validate();
  collision.validate();
}

double path_length(const std::vector<PathPoint>& path) {
  double total = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    total += std::hypot(path[i].pose.x - path[i - 1].pose.x, path[i].pose.y - path[i - 1].pose.y);
  return total;
}

int count_pivots(const std::vector<PathPoint>& path) {
  int pivots = 0;
  int last = 0;  // last non-zero direction
  for (const PathPoint& p : path) {
    if (p.direction == 0) continue;
    if (last != 0 && p.direction != last) ++pivots;
    last = p.direction;
  }
  return pivots;
}

double center_distance(const Pose& a, const Pose& b, const VehicleParams& vehicle) {
  const Point2 ca = geometric_center(a, vehicle), cb = geometric_center(b, vehicle);
  return std::hypot(ca.x - cb.x, ca.y - cb.y);
}

bool reaches_target(const Pose& final_pose, const Pose& target, const SuccessCriteria& criteria) {
  return center_distance(final_pose, target, criteria.vehicle) <= criteria.position_tol_m &&
         std::abs(angle_diff(final_pose.heading_rad, target.heading_rad)) <=
             criteria.heading_tol_rad;
}

std::size_t first_collision(const std::vector<PathPoint>& path, const CollisionChecker& checker) {
  for (std::size_t i = 0; i < path.size(); ++i)
    if (checker.collides(path[i].pose)) return i;
  return path.size();
}

CaseMetrics evaluate_case(const Scenario& scenario, const PlanResult& result, double time_s,
                          const CollisionChecker& all_obstacles, const SuccessCriteria& criteria) {
  CaseMetrics m;
  m.status = result.status;
  m.time_s = time_s;
  m.distance_m = path_length(result.path);
  m.pivots = count_pivots(result.path);
  if (result.path.empty()) return m;
  const Pose& end = result.path.back().pose;
  m.final_position_error_m = center_distance(end, scenario.target, criteria.vehicle);
  m.final_heading_error_rad = std::abs(angle_diff(end.heading_rad, scenario.target.heading_rad));
  m.reached = reaches_target(end, scenario.target, criteria);
  m.collision_free = first_collision(result.path, all_obstacles) == result.path.size();
  m.success = m.reached && m.collision_free;
  return m;
}

Summary summarize(const std::vector<CaseMetrics>& cases) {
  Summary s;
  s.n = cases.size();
  for (const CaseMetrics& c : cases) {
    if (!c.success) continue;
    ++s.successes;
    s.mean_time_s += c.time_s;
    s.mean_distance_m += c.distance_m;
    s.mean_pivots += c.pivots;
  }
  if (s.n > 0) s.success_rate = static_cast<double>(s.successes) / static_cast<double>(s.n);
  if (s.successes > 0) {
    const double k = static_cast<double>(s.successes);
    s.mean_time_s /= k;
    s.mean_distance_m /= k;
    s.mean_pivots /= k;
  }
  return s;
}

}  // namespace parkbench::score
