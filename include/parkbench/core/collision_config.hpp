#pragma once
// Settings of the collision checker (core/collision.hpp): index cell size and safety margin.

#include <cmath>

#include "parkbench/core/error.hpp"

namespace parkbench {

struct CollisionConfig {
  double cell_size_m{1.0};  //!< edge of a spatial-index cell [m]
  //! Extra clearance: the footprint is treated as grown by this distance [m] (0 = exact).
  double safety_margin_m{0.0};
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("cell_size_m", self.cell_size_m);
    v.field("safety_margin_m", self.safety_margin_m);
  }
  //! Throws parkbench::Error naming the field: cell_size_m in [0.05, 100], margin in [0, 5].
  void validate() const;
};

// The bounds keep the index sane: a cell far below the footprint's size makes millions of
// cells, and a margin of metres makes every parking slot look blocked.
inline void CollisionConfig::validate() const {
  if (!(cell_size_m >= 0.05 && cell_size_m <= 100.0))
    throw Error(detail::field_message("CollisionConfig", "cell_size_m", cell_size_m,
                                      "must be in [0.05, 100]"));
  if (!(safety_margin_m >= 0.0 && safety_margin_m <= 5.0))
    throw Error(detail::field_message("CollisionConfig", "safety_margin_m", safety_margin_m,
                                      "must be in [0, 5]"));
}

}  // namespace parkbench
