#pragma once
// The inline implementation of core/footprint.hpp, which includes this file.
#include <algorithm>
#include <cmath>

namespace parkbench {

inline Footprint::Footprint(const VehicleParams& vehicle) : vehicle_(vehicle) {
  vehicle_.validate();
  const double lb = vehicle.rear_overhang, lf = vehicle.front_overhang;
  const double hw = 0.5 * vehicle.width, cl = vehicle.crop_l, cw = vehicle.crop_w;
  // Appendix B polygon, counter-clockwise starting at the rear-right crop.
  local_ = {{{-lb + cl, -hw},
             {lf - cl, -hw},
             {lf, -hw + cw},
             {lf, hw - cw},
             {lf - cl, hw},
             {-lb + cl, hw},
             {-lb, hw - cw},
             {-lb, -hw + cw}}};
  center_x_ = vehicle.center_offset();
  radius_ = 0.0;
  for (const Point2& v : local_) radius_ = std::max(radius_, std::hypot(v.x - center_x_, v.y));
}

inline Footprint::Vertices Footprint::vertices_at(const Pose& pose) const {
  Vertices world{};
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  for (int i = 0; i < kNumVertices; ++i) {
    const Point2& v = local_[i];
    world[i] = {pose.x + c * v.x - s * v.y, pose.y + s * v.x + c * v.y};
  }
  return world;
}

inline bool Footprint::contains_local(const Point2& p) const {
  // Convex and counter-clockwise: inside iff left of (or on) every edge.
  for (int i = 0; i < kNumVertices; ++i) {
    const Point2& a = local_[i];
    const Point2& b = local_[(i + 1) % kNumVertices];
    const double cross = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    if (cross < 0.0) return false;
  }
  return true;
}

}  // namespace parkbench
