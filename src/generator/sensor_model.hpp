#pragma once
// How the drawn outlines reach the planner: as a sensor gives them (LevelConfig's sensor
// fields). Works on the placed, world-frame polylines; private to src/generator/.
#include <cstdint>
#include <vector>

#include "parkbench/core/scenario.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/io/detail/polyline_ops.hpp"

namespace parkbench::generator::detail {

//! Applies, in order and each from its own random stream derived from `key` (so that one option
//! changes only what it acts on): resampling into sensor points sensor_spacing_m apart, one node
//! each; position noise (point_noise_m, cut at 3 sigma, never into `target_keep_out`); dropout
//! (point_dropout_prob: a missing point splits its polyline, a lone point left over is dropped);
//! clutter (clutter_points short stray polylines within clutter_radius_m of an obstacle point,
//! never inside `target_keep_out` or `start_keep_out`). Every node is rounded by `round`.
void apply_sensor(std::vector<Polyline>& lines, const LevelConfig& level, std::uint64_t key,
                  const ::parkbench::detail::ConvexRegion& target_keep_out,
                  const ::parkbench::detail::ConvexRegion& start_keep_out, double (*round)(double));

//! True when apply_sensor would change anything for this level.
bool sensor_active(const LevelConfig& level);

}  // namespace parkbench::generator::detail
