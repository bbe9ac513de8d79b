#pragma once
// Settings of the collision checker (core/collision.hpp): index cell size and safety margin.

namespace parkbench {

struct CollisionConfig {
  double cell_size_m {1.0};  //!< edge of a spatial-index cell [m]
  //! Extra clearance: the footprint is treated as grown by this distance [m] (0 = exact).
  double safety_margin_m {0.0};
  //! Throws parkbench::Error naming the field: cell_size_m finite and > 0, margin finite, >= 0.
  void validate() const;
};

}  // namespace parkbench
