// The built-in generator config (configs/generator.json is its JSON form).
#include <cmath>

#include "parkbench/generator/generator_config.hpp"

namespace parkbench::generator {

namespace {

//! r shifted by (d_min, d_max), rounded to the millimetre so that the JSON form stays short
//! (2.4, not 2.4000000000000004).
Range shifted(const Range& r, double d_min, double d_max) {
  auto mm = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  return {mm(r.min + d_min), mm(r.max + d_max)};
}

// rear_in "medium" follows ParkBench's measured distributions (docs/generator.md, measured with
// `parkbench_generate --measure`); easy widens slot and aisle, hard narrows them and adds clutter.

LevelConfig rear_in_medium() {
  LevelConfig c;
  // ParkBench: free gap across the target 2.28 / 2.87 / 3.79 m (q25 / median / q75), free space
  // ahead 4.47 / 5.39 / 6.74 m, start 5.4 / 6.0 / 6.6 m out of the slot and 2.7 / 3.5 / 4.6 m
  // along the aisle from it, mostly before it, heading within a few degrees of the aisle.
  c.slot_width_m = {2.1, 2.7};
  c.slot_depth_m = {5.0, 5.6};
  c.aisle_width_m = {3.8, 7.2};
  c.slots_per_side = 3;
  c.adjacent_occupied_prob = 0.9;
  c.car_offset_m = 0.15;
  c.gap_prob = 0.35;
  c.gap_length_m = {0.1, 0.6};
  c.hidden_side_prob = 0.7;
  c.far_row_prob = 0.35;
  c.far_wall_prob = 0.8;
  c.start_along_m = {-5.0, 1.0};
  c.start_lane = {0.25, 0.52};
  c.start_heading_deg = 4.0;
  return c;
}

LevelConfig easier(LevelConfig c) {
  c.slot_width_m = shifted(c.slot_width_m, 0.3, 0.4);
  c.aisle_width_m = shifted(c.aisle_width_m, 1.0, 1.0);
  c.start_along_m = shifted(c.start_along_m, 1.0, -1.0);
  c.occupied_prob = 0.6;
  c.adjacent_occupied_prob = 0.6;
  c.car_angle_deg = 2.0;
  c.pillar_prob = 0.0;
  c.far_row_prob = 0.3;
  c.far_wall_prob = 0.2;
  c.start_heading_deg = 0.5 * c.start_heading_deg;
  return c;
}

LevelConfig harder(LevelConfig c, double slot_min_cut_m, double slot_max_cut_m,
                   double aisle_cut_m) {
  c.slot_width_m = shifted(c.slot_width_m, -slot_min_cut_m, -slot_max_cut_m);
  c.aisle_width_m = shifted(c.aisle_width_m, -aisle_cut_m, -aisle_cut_m);
  c.occupied_prob = 0.95;
  c.adjacent_occupied_prob = 1.0;
  c.car_offset_m = 0.2;
  c.car_angle_deg = 3.0;
  c.pillar_prob = 0.3;
  c.far_row_prob = 0.6;
  c.far_wall_prob = 0.4;
  c.start_along_m = shifted(c.start_along_m, -3.0, 3.0);
  c.start_heading_deg = 2.0 * c.start_heading_deg;
  return c;
}

FamilyConfig three_levels(const LevelConfig& medium, double slot_min_cut_m, double slot_max_cut_m,
                          double aisle_cut_m) {
  FamilyConfig f;
  f.default_level = "medium";
  f.levels["easy"] = easier(medium);
  f.levels["medium"] = medium;
  f.levels["hard"] = harder(medium, slot_min_cut_m, slot_max_cut_m, aisle_cut_m);
  return f;
}

LevelConfig head_in_medium() {
  LevelConfig c = rear_in_medium();
  // Driving in forwards swings the front out wide: a head-in car needs more aisle than a
  // reversing one, and the driver starts before the slot.
  c.slot_width_m = {2.4, 2.9};
  c.aisle_width_m = {5.5, 8.0};
  c.start_along_m = {-9.0, -3.0};
  c.start_lane = {0.5, 0.8};
  return c;
}

LevelConfig parallel_medium() {
  LevelConfig c;
  c.slot_width_m = {6.0, 7.0};  // slot length along the kerb
  c.slot_depth_m = {2.2, 2.6};
  c.aisle_width_m = {4.0, 6.0};
  c.target_back_gap_m = {0.15, 0.35};
  c.slots_per_side = 2;
  c.car_offset_m = 0.15;
  c.car_depth_offset_m = 0.3;
  c.car_angle_deg = 2.0;
  c.back_boundary_prob = 0.8;
  c.pillar_prob = 0.0;
  c.far_row_prob = 0.4;
  c.far_wall_prob = 0.4;
  // A parallel parker drives past the slot and reverses in.
  c.start_along_m = {-3.0, 6.0};
  c.start_lane = {0.3, 0.6};
  return c;
}

LevelConfig angled_medium() {
  LevelConfig c = rear_in_medium();
  c.slot_angle_deg = {45.0, 75.0};
  c.slot_width_m = {2.3, 2.8};
  c.aisle_width_m = {4.0, 6.0};
  c.start_along_m = {-8.0, -3.0};
  c.start_lane = {0.4, 0.7};
  return c;
}

void add_dead_end(FamilyConfig& family, const Range& gap_m) {
  LevelConfig c = family.levels.at("medium");
  c.aisle_end_prob = 1.0;
  c.aisle_end_gap_m = gap_m;
  family.levels["dead_end"] = c;
}

//! real_lot: the family's medium slot row inside a whole car park (lot_layout.cpp), with real
//! car parks' spread of cars and starts, seen through a sensor. The distances follow what the
//! row alone cannot give: starts 5-40 m from the slot, from the same aisle, round the corner of
//! the cross aisle or from the second aisle (docs/generator.md).
void add_real_lot(FamilyConfig& family, const Range& start_along_m, int slots_per_side) {
  LevelConfig c = family.levels.at("medium");
  // Rows of city cars to large SUVs, with gaps, standing askew.
  c.car_length_m = {3.6, 5.3};
  c.car_width_m = {1.6, 2.05};
  c.car_angle_deg = 5.0;
  c.occupied_prob = 0.75;
  c.adjacent_occupied_prob = 0.8;
  c.aisle_width_m = {5.0, 8.0};
  c.slots_per_side = slots_per_side;  // a row of about 45 m
  c.far_row_prob = 0.85;
  c.far_wall_prob = 0.5;
  c.back_boundary_prob = 0.8;
  c.pillar_prob = 0.3;
  c.pillar_size_m = {0.4, 0.8};
  // The car park around the row.
  c.lot_prob = 1.0;
  c.cross_aisle_width_m = {5.0, 8.0};
  c.second_aisle_width_m = {5.0, 8.0};
  c.island_width_m = {0.8, 2.0};
  c.bush_prob = 0.5;
  c.bush_radius_m = {0.3, 0.9};
  c.outline_jitter_m = 0.1;
  // Starts 5-40 m away: 60 % in the row's aisle, 20 % round the corner, 20 % from the next aisle.
  c.start_along_m = start_along_m;
  c.start_distance_m = {5.0, 40.0};
  c.start_lane = {0.3, 0.7};
  c.start_heading_deg = 8.0;
  c.start_cross_aisle_prob = 0.2;
  c.start_second_aisle_prob = 0.2;
  // The sensor: cars seen from the aisle, points every 10 cm with 3 cm of noise, 5 % of them
  // missing, and stray points.
  c.facing_outline_prob = 0.7;
  c.facing_side_share = {0.2, 0.6};
  c.gap_prob = 0.3;
  c.sensor_spacing_m = 0.1;
  c.point_noise_m = 0.03;
  c.point_dropout_prob = 0.05;
  c.clutter_points = {0.0, 40.0};
  c.clutter_radius_m = 0.6;
  c.check_hybrid_preset = "default";
  family.levels["real_lot"] = c;
}

}  // namespace

GeneratorConfig default_generator_config() {
  GeneratorConfig c;
  // Hard: tighter slots (the perpendicular ones are at the car's width + 0.1 m already) and
  // aisles, more clutter, a wider spread of starts.
  c.rear_in = three_levels(rear_in_medium(), 0.0, 0.3, 0.5);
  c.head_in = three_levels(head_in_medium(), 0.1, 0.3, 0.5);
  c.parallel = three_levels(parallel_medium(), 0.4, 0.4, 0.5);
  c.angled = three_levels(angled_medium(), 0.1, 0.3, 0.5);
  // dead_end: medium with a wall across the aisle ahead of the start. ParkBench's drivers mostly
  // stop close to one (free distance ahead of the front bumper 0.7 / 1.3 / 2.2 / 4.2 m at q10 /
  // q25 / median / q75, 63 % under 3 m; docs/generator.md), which no other level has. Head-in and
  // angled drivers start farther before the slot, so their wall stands farther ahead.
  add_dead_end(c.rear_in, {0.3, 4.5});
  add_dead_end(c.head_in, {2.5, 8.0});
  add_dead_end(c.parallel, {0.5, 4.5});
  add_dead_end(c.angled, {2.5, 8.0});
  // Rear-in and parallel drivers often pass the slot and reverse; head-in and angled ones
  // arrive before it.
  add_real_lot(c.rear_in, {-30.0, 12.0}, 8);
  add_real_lot(c.head_in, {-30.0, -4.0}, 8);
  add_real_lot(c.parallel, {-30.0, 12.0}, 3);
  add_real_lot(c.angled, {-30.0, -4.0}, 7);
  return c;
}

}  // namespace parkbench::generator
