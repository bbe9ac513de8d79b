#pragma once
// The box an episode stays inside (the out-of-bounds check of Eq. (2)).
#include "parkbench/core/pose.hpp"

namespace parkbench {

//! Axis-aligned box in the world frame.
struct Bounds {
  double min_x{0.0}, min_y{0.0}, max_x{0.0}, max_y{0.0};  //!< [m]
  bool contains(const Point2& p) const {
    return p.x >= min_x && p.x <= max_x && p.y >= min_y && p.y <= max_y;
  }
};

}  // namespace parkbench
