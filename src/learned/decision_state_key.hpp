#pragma once
// The loop guard's grid of decision states, shared by the rollout (which records them) and the
// shield (which avoids them).
#include <cmath>
#include <cstdint>

#include "parkbench/core/pose.hpp"
#include "parkbench/env/lookahead.hpp"

namespace parkbench::detail {

//! A decision state on a 2 cm / 0.5 deg / 1 deg-of-steering grid, with the last motion sign
//! (16 bits per coordinate: the grid wraps every 1.3 km, far beyond any scene).
inline std::uint64_t state_key(const LookaheadState& s) {
  auto cell = [](double v, double size) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / size)) & 0xFFFF);
  };
  const VehicleState& v = s.vehicle;
  return cell(v.pose.x, 0.02) | cell(v.pose.y, 0.02) << 16 |
         cell(v.pose.heading_rad, deg_to_rad(0.5)) << 32 |
         (cell(v.steer_rad, deg_to_rad(1.0)) & 0xFF) << 48 |
         static_cast<std::uint64_t>(s.last_direction + 1) << 56;
}

}  // namespace parkbench::detail
