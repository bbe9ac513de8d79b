#pragma once
// Size limits on what one scene may hold, so that a hostile or mistaken input fails with a
// parkbench::Error instead of exhausting memory (the bounds are listed in docs/reliability.md,
// with the limits on files, JSON text and configs).
#include <cstddef>

namespace parkbench {

//! Most obstacle points, and most polyline nodes, one scene may have: the loader (counting before
//! it interpolates), the collision checker and World reject more, which bounds a scene's memory at
//! ~0.2 GB. ParkBench scenes have a few thousand points.
inline constexpr std::size_t kMaxObstaclePoints = 1'000'000;

}  // namespace parkbench
