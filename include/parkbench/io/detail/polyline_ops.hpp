#pragma once
// Geometry used by the scenario loader: resampling polylines and cutting them out of a convex
// polygon (the target footprint). Internal; exposed only so that the tests can reach it.
#include <array>
#include <cstddef>
#include <vector>

#include "parkbench/core/footprint.hpp"
#include "parkbench/core/scenario.hpp"

namespace parkbench::detail {

//! Points along a polyline at most `spacing_m` apart: both end nodes included, every node
//! included exactly once, zero-length segments skipped. Appends to `out`.
void interpolate_polyline(const Polyline& line, double spacing_m, std::vector<Point2>& out);
//! How many points interpolate_polyline appends, without making them (a double: a hostile
//! polyline may ask for more than any integer type counts).
double interpolated_point_count(const Polyline& line, double spacing_m);

//! A convex polygon (counter-clockwise) grown outward by `margin_m` along its edge normals.
class ConvexRegion {
public:
  ConvexRegion(const Footprint::Vertices& vertices_ccw, double margin_m);
  //! Inside or on the boundary of the grown polygon.
  bool contains(const Point2& p) const;
  //! Parameter interval [t_in, t_out] of a -> b that lies inside; false if none (or only a
  //! touching point shorter than 1e-9 of the segment).
  bool clip(const Point2& a, const Point2& b, double& t_in, double& t_out) const;

private:
  std::array<Point2, Footprint::kNumVertices> a_{};  //!< a point on each edge
  std::array<Point2, Footprint::kNumVertices> n_{};  //!< outward unit normal of each edge
  double margin_m_{0.0};
};

//! Removes every part of `lines` inside `region`, splitting a polyline where it enters and
//! leaves. Returns how many polylines were cut.
std::size_t cut_polylines(std::vector<Polyline>& lines, const ConvexRegion& region);

}  // namespace parkbench::detail
