#pragma once
// CollisionChecker::collides_brute_force(), the reference answer the tests and benchmarks hold
// the indexed check against: every segment and point, no index, on Boost.Geometry. Kept out of
// core/collision.hpp so that the many files that check collisions do not parse Boost.Geometry.
// Boost 1.74's Geometry still includes a header it deprecated itself; the notice is not ours.
#ifndef BOOST_ALLOW_DEPRECATED_HEADERS
#define BOOST_ALLOW_DEPRECATED_HEADERS
#endif
#include <boost/geometry/algorithms/covered_by.hpp>
#include <boost/geometry/algorithms/intersects.hpp>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/detail/boost_point.hpp"

namespace parkbench {

inline bool CollisionChecker::collides_brute_force(const Pose& pose) const {
  namespace bg = boost::geometry;
  using detail::BgPolygon;
  using detail::BgSegment;
  if (!is_finite(pose)) return true;
  BgPolygon polygon;
  for (const Point2& v : impl_->shape.vertices(impl_->center_x))
    polygon.outer().push_back(to_world(pose, v));
  polygon.outer().push_back(polygon.outer().front());
  for (const detail::collision::Segment& seg : impl_->segments) {
    const bool degenerate = seg.a.x == seg.b.x && seg.a.y == seg.b.y;
    if (degenerate ? bg::covered_by(seg.a, polygon)
                   : bg::intersects(BgSegment(seg.a, seg.b), polygon))
      return true;
  }
  for (const Point2& p : impl_->points)
    if (bg::covered_by(p, polygon)) return true;
  return false;
}

}  // namespace parkbench
