#pragma once
// parkbench::Point2 as a Boost.Geometry point, registered once for every header that runs
// Boost.Geometry on it (the reference collision test, the clearance).
// Boost 1.74's Geometry still includes a header it deprecated itself; the notice is not ours.
#ifndef BOOST_ALLOW_DEPRECATED_HEADERS
#define BOOST_ALLOW_DEPRECATED_HEADERS
#endif
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/register/point.hpp>
#include <boost/geometry/geometries/segment.hpp>

#include "parkbench/core/pose.hpp"

BOOST_GEOMETRY_REGISTER_POINT_2D(parkbench::Point2, double, boost::geometry::cs::cartesian, x, y)

namespace parkbench::detail {
using BgPolygon = boost::geometry::model::polygon<Point2, /*ClockWise=*/false, /*Closed=*/true>;
using BgSegment = boost::geometry::model::segment<Point2>;
}  // namespace parkbench::detail
