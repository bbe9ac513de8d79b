#pragma once
// How much room the car has where it stands: the distance from its 8-vertex footprint to the
// nearest obstacle. A planner asked for a clearance cannot keep more than its start and its
// target leave, so it asks for what is there (planners/hybrid_astar.hpp, the headroom).
// Boost 1.74's Geometry still includes a header it deprecated itself; the notice is not ours.
#ifndef BOOST_ALLOW_DEPRECATED_HEADERS
#define BOOST_ALLOW_DEPRECATED_HEADERS
#endif
#include <algorithm>
#include <boost/geometry/algorithms/distance.hpp>
#include <boost/geometry/strategies/strategies.hpp>
#include <cmath>
#include <limits>

#include "parkbench/core/detail/boost_point.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/core/scenario.hpp"

namespace parkbench {

//! Euclidean distance from the footprint at `pose` to the nearest obstacle polyline or point of
//! `scenario` [m]: 0 where one touches or lies inside it, `up_to_m` where none is nearer than
//! that (+infinity: the exact distance; with no obstacles +infinity), 0 for a non-finite pose.
//! Exact (Boost.Geometry); every obstacle is looked at, so it is for set-up, not a hot path.
inline double footprint_clearance(const Scenario& scenario, const VehicleParams& vehicle,
                                  const Pose& pose,
                                  double up_to_m = std::numeric_limits<double>::infinity()) {
  namespace bg = boost::geometry;
  if (!is_finite(pose)) return 0.0;
  const Footprint footprint(vehicle);
  detail::BgPolygon polygon;
  for (const Point2& v : footprint.vertices_at(pose)) polygon.outer().push_back(v);
  polygon.outer().push_back(polygon.outer().front());
  // Anything farther from the footprint's circle than the best so far cannot be nearer.
  const Point2 c = to_world(pose, footprint.bounding_center_local());
  const double radius = footprint.bounding_radius();
  double best = up_to_m;
  auto far = [&](const Point2& a, const Point2& b) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double t = std::clamp(
        dx == 0.0 && dy == 0.0 ? 0.0 : ((c.x - a.x) * dx + (c.y - a.y) * dy) / (dx * dx + dy * dy),
        0.0, 1.0);
    return std::hypot(a.x + t * dx - c.x, a.y + t * dy - c.y) - radius >= best;
  };
  auto segment = [&](const Point2& a, const Point2& b) {
    if (far(a, b)) return;
    const double d = a.x == b.x && a.y == b.y ? bg::distance(a, polygon)
                                              : bg::distance(detail::BgSegment(a, b), polygon);
    best = std::min(best, d);
  };
  for (const Polyline& line : scenario.obstacles) {
    if (line.nodes.size() == 1) segment(line.nodes[0], line.nodes[0]);  // a point obstacle
    for (std::size_t n = 1; n < line.nodes.size(); ++n) segment(line.nodes[n - 1], line.nodes[n]);
  }
  for (const Point2& p : scenario.obstacle_points) segment(p, p);
  return best;
}

//! How much farther than its margin the collision checker's grown footprint reaches: it grows
//! the octagon with mitred corners, 1 / cos(a / 2) times the margin out at a corner that turns
//! by a (a quarter turn for a plain rectangle). A pose whose clearance is at least this times a
//! margin is free at that margin.
inline double margin_reach(const VehicleParams& vehicle) {
  double turn = kPi / 2.0;
  if (vehicle.crop_l > 0.0 && vehicle.crop_w > 0.0) {
    const double chamfer = std::atan2(vehicle.crop_w, vehicle.crop_l);
    turn = std::max(chamfer, kPi / 2.0 - chamfer);
  }
  return 1.0 / std::cos(turn / 2.0);
}

}  // namespace parkbench
