#pragma once
// The discrete primitive actions of paper appendix D (Table "action_space"), as data.
#include <array>
#include <cmath>
#include <cstddef>

#include "parkbench/core/bicycle_model.hpp"
#include "parkbench/core/detail/require.hpp"

namespace parkbench {

//! One primitive: steering increment and signed speed held for one time step.
struct Primitive {
  double dsteer_deg{0.0};  //!< steering increment [deg]
  double speed_mps{0.0};   //!< signed longitudinal speed [m/s]
  const char* name{""};    //!< human-readable description
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("dsteer_deg", self.dsteer_deg);
    v.field("speed_mps", self.speed_mps);
    v.label("name", self.name);  // the paper's fixed description: written, never read
  }
};

inline constexpr std::size_t kNumPrimitives = 8;

//! The action set: primitives and the time step that turns a speed into a displacement.
struct ActionSet {
  double dt_s{0.1};  //!< time step [s]; ds = speed * dt (0.08 m at 0.8 m/s)
  std::array<Primitive, kNumPrimitives> primitives{{
      {-8.0, +0.8, "turn right, forward"},
      {0.0, +0.8, "straight, forward"},
      {+8.0, +0.8, "turn left, forward"},
      {-8.0, -0.8, "turn right, reverse"},
      {0.0, -0.8, "straight, reverse"},
      {+8.0, -0.8, "turn left, reverse"},
      {-8.0, 0.0, "pre-steer right"},
      {+8.0, 0.0, "pre-steer left"},
  }};

  //! The bicycle-model control of primitive `index` (0 <= index < kNumPrimitives).
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("dt_s", self.dt_s);
    v.list("primitives", self.primitives);
  }

  Control control(std::size_t index) const {
    const Primitive& p = primitives[index];
    return {p.speed_mps * dt_s, deg_to_rad(p.dsteer_deg)};
  }
  //! Throws parkbench::Error on a non-positive or non-finite dt or primitive value.
  void validate() const {
    detail::require_positive("ActionSet", "dt_s", dt_s);
    for (const Primitive& p : primitives) {
      detail::require(std::isfinite(p.dsteer_deg) && std::abs(p.dsteer_deg) <= 90.0, "ActionSet",
                      "primitives[].dsteer_deg", p.dsteer_deg, "must be finite and within +-90");
      detail::require(std::isfinite(p.speed_mps) && std::abs(p.speed_mps) <= 20.0, "ActionSet",
                      "primitives[].speed_mps", p.speed_mps, "must be finite and within +-20");
    }
  }
};

}  // namespace parkbench
