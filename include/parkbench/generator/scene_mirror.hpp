#pragma once
// Mirrored scenes: free augmentation, the same car park seen with left and right swapped.
#include "parkbench/core/scenario.hpp"

namespace parkbench::generator {

//! The scene reflected across the target's axis (the line through the target's rear axle along
//! its heading): left and right swap, the target stays where it is, the start's heading is
//! reflected. Every polyline node and obstacle point is reflected by the same formula and
//! nothing is re-interpolated, so the i-th point of the mirror is the mirror of the i-th point.
//! Named "<name>_mirror". Never throws.
Scenario mirror_scene(const Scenario& scene);

}  // namespace parkbench::generator
