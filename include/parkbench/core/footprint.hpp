#pragma once
// The 8-vertex cropped-rectangle footprint of paper appendix B.
#include <array>

#include "parkbench/core/vehicle.hpp"

namespace parkbench {

//! Vehicle outline as a convex octagon in the vehicle frame (rear-axle centre at the origin),
//! counter-clockwise, vertex order as in the paper's matrix.
class Footprint {
public:
  static constexpr int kNumVertices = 8;
  using Vertices = std::array<Point2, kNumVertices>;

  explicit Footprint(const VehicleParams& vehicle = {});

  const Vertices& vertices_local() const { return local_; }
  //! The vertices placed at a rear-axle pose in the world frame.
  Vertices vertices_at(const Pose& pose) const;
  //! Circle around the local origin-shifted centre that contains the footprint.
  Point2 bounding_center_local() const { return {center_x_, 0.0}; }
  double bounding_radius() const { return radius_; }
  //! Exact point-in-footprint test for a point given in the vehicle frame (boundary counts).
  bool contains_local(const Point2& p) const;
  const VehicleParams& vehicle() const { return vehicle_; }

private:
  VehicleParams vehicle_;
  Vertices local_{};
  double center_x_{0.0};
  double radius_{0.0};
};

}  // namespace parkbench

#include "parkbench/core/detail/footprint_impl.hpp"
