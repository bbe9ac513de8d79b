// Example 05: the planning core by include path alone, no parkbench library linked.
//
// Builds a perpendicular slot in code (two parked cars and a kerb as obstacle polylines), checks
// poses for collision with the grid-indexed checker (and against its Boost.Geometry reference),
// and computes the shortest Reeds-Shepp path from a pose in the aisle into the slot, sampled every
// 0.1 m, counting the samples that would touch an obstacle. Everything here is header-only
// (target parkbench::core); CI also compiles it with a plain
//   g++ -std=c++17 -O2 -I include examples/05_core_only.cpp
#include <cmath>
#include <cstddef>
#include <cstdio>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/collision_brute_force.hpp"
#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/core/vehicle.hpp"

namespace {

//! A closed rectangle as a polyline, with its outline sampled every 0.1 m as obstacle points
//! (what the scenario loader of parkbench::io would interpolate).
void add_box(parkbench::Scenario& scenario, double x0, double y0, double x1, double y1) {
  parkbench::Polyline box;
  box.nodes = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
  for (std::size_t i = 1; i < box.nodes.size(); ++i) {
    const parkbench::Point2 a = box.nodes[i - 1], b = box.nodes[i];
    const int steps = static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / 0.1);
    for (int k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      scenario.obstacle_points.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  }
  scenario.obstacles.push_back(box);
}

}  // namespace

int main() {
  using namespace parkbench;
  // A 3 m wide slot between two parked cars, open towards the aisle at y > 0; the kerb at y = -6.
  Scenario scenario;
  scenario.name = "core_only_slot";
  scenario.start = {-4.0, 3.5, 0.0};
  scenario.target = {1.5, -4.8, kPi / 2};    // rear axle in the slot, nose towards the aisle
  add_box(scenario, -1.0, -5.5, 0.0, -0.5);  // left neighbour
  add_box(scenario, 3.0, -5.5, 4.0, -0.5);   // right neighbour
  add_box(scenario, -6.0, -6.5, 9.0, -6.0);  // kerb

  const VehicleParams vehicle;  // the ParkBench car of the paper
  const CollisionChecker checker(scenario, vehicle);
  std::printf("%zu segments, %zu points\n", checker.num_segments(), checker.num_points());
  const Pose poses[] = {scenario.start, scenario.target, {0.0, -3.0, 0.0}};
  for (const Pose& pose : poses)
    std::printf("pose (%5.2f, %5.2f, %5.2f rad): %s (reference: %s)\n", pose.x, pose.y,
                pose.heading_rad, checker.collides(pose) ? "collides" : "free",
                checker.collides_brute_force(pose) ? "collides" : "free");

  // Reeds-Shepp ignores obstacles: the samples that touch one tell whether the path is usable.
  const double radius = vehicle.min_turning_radius();
  const auto path = rs::shortest_path(scenario.start, scenario.target, radius);
  if (!path) return 1;
  const auto samples = rs::interpolate(*path, scenario.start, radius, 0.1, vehicle.wheelbase);
  int touching = 0;
  for (const PathPoint& p : samples) touching += checker.collides(p.pose) ? 1 : 0;
  std::printf("Reeds-Shepp %s: %.2f m, %zu samples, %d touch an obstacle\n", path->word().c_str(),
              path->total_length, samples.size(), touching);
  return 0;
}
