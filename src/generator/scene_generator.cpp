// Procedural parking scenes. Every family is built in the slot frame of generator_config.hpp
// (aisle along +x above y = 0, slot row below, target slot at x = 0, travel along +x), then
// mirrored for the other travel direction and placed in the world with a random rotation.
#include "parkbench/generator/scene_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/core/hash.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/io/detail/polyline_ops.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "scene_builder.hpp"
#include "sensor_model.hpp"

namespace parkbench::generator {

const char* to_string(Family family) { return config::name_of(family, kFamilyNames); }

Family family_from_string(const std::string& name) {
  for (const config::Choice<Family>& f : kFamilyNames)
    if (name == f.name) return f.value;
  throw Error("unknown scene family '" + name +
              "'; known families: " + config::names_list(kFamilyNames));
}

namespace {

using namespace detail;

//! A random parked car of a slot: size, offsets and yaw from the level. `axis_rad` is the slot
//! axis pointing out of the slot towards the aisle; `mouth` is where that axis crosses y = 0;
//! `back_y` the slot's back line. The car is pushed out of the slot until it clears the back line.
Box parked_car(SceneBuilder& b, const Point2& mouth, double axis_rad, double depth_m, double back_y,
               double max_offset_m) {
  const LevelConfig& l = b.level();
  Rng& rng = b.rng();
  Box car;
  car.length_m = draw(rng, l.car_length_m);
  car.width_m = draw(rng, l.car_width_m);
  car.yaw_rad = axis_rad + symmetric(rng, deg_to_rad(l.car_angle_deg));
  const Point2 axis{std::cos(axis_rad), std::sin(axis_rad)};
  const Point2 across{-axis.y, axis.x};
  // From the mouth into the slot: the car's back end sits 0.15 m to car_depth_offset_m + 0.15 m
  // short of the slot's depth.
  const double depth_of_center =
      depth_m - 0.15 - rng.uniform(0.0, l.car_depth_offset_m) - 0.5 * car.length_m;
  car.center =
      add(add(mouth, scale(axis, -depth_of_center)), scale(across, symmetric(rng, max_offset_m)));
  const double low = car.min_y() - (back_y + 0.1);
  if (low < 0.0 && axis.y > 1e-6) car.center = add(car.center, scale(axis, -low / axis.y));
  return car;
}

//! The rear-axle pose of the ego car parked in a slot along `axis_rad` (towards the aisle):
//! facing the aisle (rear-in) or facing the slot's back (head-in), its far end `back_gap` in
//! front of the back line, measured at its lowest footprint corner.
Pose parked_target(const Footprint& footprint, const VehicleParams& v, const Point2& mouth,
                   double axis_rad, double back_y, double back_gap, double offset_m,
                   double yaw_error_rad, bool facing_aisle) {
  (void)v;
  const Point2 axis{std::cos(axis_rad), std::sin(axis_rad)};
  const Point2 across{-axis.y, axis.x};
  const double heading = (facing_aisle ? axis_rad : axis_rad + kPi) + yaw_error_rad;
  // Start with the rear axle on the axis at the mouth, then slide along the axis until the
  // lowest corner sits back_gap above the back line.
  Pose pose{mouth.x + offset_m * across.x, mouth.y + offset_m * across.y, heading};
  double low = pose.y;
  for (const Point2& c : footprint.vertices_at(pose)) low = std::min(low, c.y);
  const double shift = (low - (back_y + back_gap)) / axis.y;  // axis.y > 0 for every slot row
  pose.x -= shift * axis.x;
  pose.y -= shift * axis.y;
  return pose;
}

//! Perpendicular (rear-in, head-in) and angled rows below the aisle, and the target in it.
LocalScene build_slot_row(SceneBuilder& b, Family family, const Footprint& footprint) {
  const LevelConfig& l = b.level();
  const VehicleParams& v = b.vehicle();
  Rng& rng = b.rng();
  const double width = draw(rng, l.slot_width_m);
  const double depth = draw(rng, l.slot_depth_m);
  const double angle = family == Family::Angled ? deg_to_rad(draw(rng, l.slot_angle_deg)) : kHalfPi;
  // Axis out of the slot towards the aisle: straight up for perpendicular slots; for angled
  // ones tilted back against the travel direction, so that a driver along +x turns in forwards.
  const double axis_rad = kPi - angle;
  const double pitch = width / std::sin(angle);  // slot spacing along the aisle
  const double back_y = -depth * std::sin(angle);
  LocalScene scene;
  scene.back_y_m = back_y;
  scene.aisle_width_m = draw(rng, l.aisle_width_m);
  const bool facing_aisle = family == Family::RearIn;
  const double back_gap = draw(rng, l.target_back_gap_m);
  // Each draw is its own statement: arguments of one call are evaluated in an unspecified order
  // (GCC right to left, Clang left to right), and a seed must give one scene with any compiler.
  // The order is the one every documented seed's scenes were made in.
  const double angle_offset_rad = symmetric(rng, deg_to_rad(l.target_angle_deg));
  const double lateral_offset_m = symmetric(rng, l.target_offset_m);
  scene.target = parked_target(footprint, v, {0.0, 0.0}, axis_rad, back_y, back_gap,
                               lateral_offset_m, angle_offset_rad, facing_aisle);
  const int n = l.slots_per_side;
  const Footprint::Vertices target_vertices = footprint.vertices_at(scene.target);
  // Inner slots first, so that a car pushed aside by the target pushes the next one in turn.
  for (int k = 1; k <= 2 * n; ++k) {
    const int i = (k % 2 == 1 ? 1 : -1) * ((k + 1) / 2);
    const double p = std::abs(i) == 1 ? l.adjacent_occupied_prob : l.occupied_prob;
    if (!chance(rng, p)) continue;
    Box car = parked_car(b, {i * pitch, 0.0}, axis_rad, depth, back_y, l.car_offset_m);
    if (b.make_room(car, target_vertices, {i > 0 ? 1.0 : -1.0, 0.0})) b.draw_car(car, -1);
  }
  scene.row_half_length_m = (n + 0.5) * pitch;
  if (chance(rng, l.back_boundary_prob)) {
    const double y = back_y - rng.uniform(0.0, 0.3);
    b.draw_line(-scene.row_half_length_m, scene.row_half_length_m, y,
                chance(rng, l.back_fence_prob));
  }
  // Pillars at the back ends of the slot lines, where they leave the cars and the target room.
  const ::parkbench::detail::ConvexRegion keep_clear(target_vertices, kCarClearance_m);
  for (int i = -n; i < n; ++i) {
    if (!chance(rng, l.pillar_prob)) continue;
    Box pillar;
    pillar.length_m = pillar.width_m = draw(rng, l.pillar_size_m);
    pillar.yaw_rad = axis_rad;
    const Point2 axis{std::cos(axis_rad), std::sin(axis_rad)};
    const Point2 line_back{(i + 0.5) * pitch + back_y * axis.x / axis.y, back_y};
    pillar.center = add(line_back, scale(axis, 0.5 * pillar.length_m));
    if (!b.overlaps_any_box(pillar, 0.05) && !box_meets_region(pillar, keep_clear, target_vertices))
      b.draw_pillar(pillar);
  }
  return scene;
}

LocalScene build_parallel_row(SceneBuilder& b, const Footprint& footprint) {
  const LevelConfig& l = b.level();
  const VehicleParams& v = b.vehicle();
  Rng& rng = b.rng();
  const double length = draw(rng, l.slot_width_m);
  const double depth = draw(rng, l.slot_depth_m);
  const double back_y = -depth;
  LocalScene scene;
  scene.back_y_m = back_y;
  scene.aisle_width_m = draw(rng, l.aisle_width_m);
  // The target: facing the travel direction, centred in the slot (up to target_offset_m along
  // it), back_gap from the kerb side.
  const double back_gap = draw(rng, l.target_back_gap_m);
  const double along = symmetric(rng, l.target_offset_m);
  Pose target{along - v.center_offset(), 0.0, symmetric(rng, deg_to_rad(l.target_angle_deg))};
  double low = 0.0;
  for (const Point2& c : footprint.vertices_at(target)) low = std::min(low, c.y);
  target.y = back_y + back_gap - low;
  scene.target = target;
  const int n = std::max(1, l.slots_per_side);
  const Footprint::Vertices target_vertices = footprint.vertices_at(scene.target);
  for (int k = 1; k <= 2 * n; ++k) {
    const int i = (k % 2 == 1 ? 1 : -1) * ((k + 1) / 2);
    const double p = std::abs(i) == 1 ? l.adjacent_occupied_prob : l.occupied_prob;
    if (!chance(rng, p)) continue;
    Box car;
    car.length_m = draw(rng, l.car_length_m);
    car.width_m = draw(rng, l.car_width_m);
    car.yaw_rad = symmetric(rng, deg_to_rad(l.car_angle_deg));
    car.center = {i * length + symmetric(rng, l.car_depth_offset_m), 0.0};
    car.center.y = back_y + 0.1 + rng.uniform(0.0, l.car_offset_m) + 0.5 * car.width_m;
    const double low_car = car.min_y() - (back_y + 0.05);
    if (low_car < 0.0) car.center.y -= low_car;
    // The kerb side is hidden from the aisle.
    Box rotated = car;
    rotated.yaw_rad += kHalfPi;
    std::swap(rotated.length_m, rotated.width_m);
    if (b.make_room(rotated, target_vertices, {i > 0 ? 1.0 : -1.0, 0.0})) b.draw_car(rotated, -1);
  }
  scene.row_half_length_m = (n + 0.5) * length;
  if (chance(rng, l.back_boundary_prob)) {
    const bool fence = chance(rng, l.back_fence_prob);  // drawn first (see build_slot_row)
    b.draw_line(-scene.row_half_length_m, scene.row_half_length_m, back_y - rng.uniform(0.0, 0.2),
                fence);
  }
  return scene;
}

//! The far side of the aisle (y > aisle width): a facing row of cars, a wall, or nothing.
//! Returns the y where what it drew ends (the aisle's far edge when it drew nothing).
double build_far_side(SceneBuilder& b, Family family, const LocalScene& scene) {
  const LevelConfig& l = b.level();
  Rng& rng = b.rng();
  const double y0 = scene.aisle_width_m;
  const double half = scene.row_half_length_m;
  if (chance(rng, l.far_row_prob)) {
    if (family == Family::Parallel) {
      for (double x = -half + rng.uniform(0.0, 3.0); x < half;) {
        const double car_length = draw(rng, l.car_length_m);
        if (chance(rng, l.occupied_prob)) {
          Box car;
          car.length_m = draw(rng, l.car_width_m);
          car.width_m = car_length;
          car.yaw_rad = kHalfPi + symmetric(rng, deg_to_rad(l.car_angle_deg));
          car.center = {x + 0.5 * car_length,
                        y0 + 0.1 + 0.5 * car.length_m + rng.uniform(0.0, l.car_offset_m)};
          b.draw_car(car, 1);
        }
        x += car_length + rng.uniform(0.6, 1.5);
      }
      return y0 + 0.2 + l.car_width_m.max + l.car_offset_m;
    } else {
      const double width = draw(rng, l.slot_width_m);
      const double depth = draw(rng, l.slot_depth_m);
      const double phase = rng.uniform(0.0, width);
      for (double x = -half + phase; x < half; x += width) {
        if (!chance(rng, l.occupied_prob)) continue;
        // Facing row: slot axis pointing down into the aisle; the car's back end lies at the
        // row's back line y0 + depth.
        Box car;
        car.length_m = draw(rng, l.car_length_m);
        car.width_m = draw(rng, l.car_width_m);
        car.yaw_rad = -kHalfPi + symmetric(rng, deg_to_rad(l.car_angle_deg));
        const double back = y0 + depth - 0.15 - rng.uniform(0.0, l.car_depth_offset_m);
        car.center = {x + symmetric(rng, l.car_offset_m), back - 0.5 * car.length_m};
        const double low = car.min_y() - (y0 + 0.05);
        if (low < 0.0) car.center.y -= low;
        b.draw_car(car, -1);  // -x end of a car with yaw -pi/2 is its end at the far back
      }
      // A car longer than the slot is pushed out of it at the front, not through its back.
      return y0 + std::max(depth, 0.05 + l.car_length_m.max) + 0.1;
    }
  } else if (chance(rng, l.far_wall_prob)) {
    const bool fence = chance(rng, l.back_fence_prob);  // drawn first (see build_slot_row)
    b.draw_line(-half, half, y0 + rng.uniform(0.0, 0.3), fence);
    return y0 + 0.4;
  }
  return y0;
}

Pose round_pose(const Pose& p) {
  return {round_to_grid(p.x), round_to_grid(p.y), round_to_grid(normalize_angle(p.heading_rad))};
}

}  // namespace

Scenario generate_scene(const GeneratorConfig& config, Family family, const std::string& level_name,
                        std::uint64_t seed, std::size_t index) {
  const LevelConfig& level = config.level(family, level_name);
  const std::string resolved = config.level_name(family, level_name);
  // One stream per (family, level, seed, index): scenes never share random numbers, so a set is
  // the same for any thread count and any subset of indices.
  std::uint64_t key = mix64(seed ^ mix64(fnv1a(std::string(to_string(family)) + "/" + resolved)));
  key = mix64(key ^ mix64(static_cast<std::uint64_t>(index) + 0x9E3779B97F4A7C15ULL));
  Rng rng(key);

  const VehicleParams& v = config.vehicle;
  const Footprint footprint(v);
  SceneBuilder builder(level, v, rng);
  LocalScene local = family == Family::Parallel ? build_parallel_row(builder, footprint)
                                                : build_slot_row(builder, family, footprint);
  local.far_back_y_m = build_far_side(builder, family, local);
  // The car park around the row: drawn only for a level that has one, so that the others keep
  // every random draw they had before it existed.
  LotLayout lot;
  if (level.lot_prob > 0.0 && chance(rng, level.lot_prob)) lot = build_lot(builder, local);

  // World placement: optional mirror (travel along -x), a random rotation and offset.
  const bool mirror = chance(rng, level.reverse_travel_prob);
  const double rotation = rng.uniform(-kPi, kPi);
  const Point2 offset{rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0)};
  auto place_point = [&](Point2 p) {
    if (mirror) p.x = -p.x;
    const Point2 r = rotate(p, rotation);
    return Point2{round_to_grid(r.x + offset.x), round_to_grid(r.y + offset.y)};
  };
  auto place_pose = [&](const Pose& p) {
    const Point2 xy = place_point({p.x, p.y});
    const double h = (mirror ? kPi - p.heading_rad : p.heading_rad) + rotation;
    return round_pose({xy.x, xy.y, h});
  };

  Scenario scene;
  scene.name = std::string(to_string(family)) + "_" + resolved + "_" + std::to_string(seed) + "_" +
               std::to_string(index);
  scene.target = place_pose(local.target);
  // Safety net: no fragment may come near the target footprint (the builders keep their clearance
  // by construction and validate(); this keeps the loader's clearing a no-op in every case).
  const ::parkbench::detail::ConvexRegion keep_out(footprint.vertices_at(scene.target),
                                                   kTargetClearance_m);
  const LoaderConfig loader{};
  auto place_obstacles = [&](std::size_t first) {
    for (std::size_t i = first; i < builder.obstacles().size(); ++i) {
      const Polyline& line = builder.obstacles()[i];
      Polyline placed;
      placed.nodes.reserve(line.nodes.size());
      for (const Point2& p : line.nodes) placed.nodes.push_back(place_point(p));
      bool near_target = false;
      for (std::size_t k = 0; k < placed.nodes.size() && !near_target; ++k) {
        double t0 = 0.0, t1 = 0.0;
        near_target = keep_out.contains(placed.nodes[k]) ||
                      (k + 1 < placed.nodes.size() &&
                       keep_out.clip(placed.nodes[k], placed.nodes[k + 1], t0, t1));
      }
      if (near_target || placed.nodes.size() < 2) continue;
      ::parkbench::detail::interpolate_polyline(placed, loader.point_spacing_m,
                                                scene.obstacle_points);
      scene.obstacles.push_back(std::move(placed));
    }
  };
  place_obstacles(0);

  // The start: in the aisle, heading along it, where the level puts the driver; resampled until
  // its footprint is free (a start that stays blocked is left to the solvability check).
  const CollisionChecker checker(scene.obstacles, scene.obstacle_points, v, CollisionConfig{});
  Pose local_start{};
  const double lot_start_prob = level.start_cross_aisle_prob + level.start_second_aisle_prob;
  for (int attempt = 0; attempt < 32; ++attempt) {
    // Where the driver is: the row's aisle, or (in a lot) the cross or the second aisle. Drawn
    // only where there is a choice, so that the other levels keep their draws.
    const double where = lot.present && lot_start_prob > 0.0 ? rng.uniform() : 1.0;
    Point2 center{};
    double heading = 0.0;
    if (where < level.start_cross_aisle_prob) {
      // Coming down the cross aisle towards the row's aisle: round a corner to the slot.
      const double lane = draw(rng, level.start_lane);
      heading = -kHalfPi + symmetric(rng, deg_to_rad(level.start_heading_deg));
      center = {lot.cross_x0_m + lane * lot.cross_width_m,
                rng.uniform(local.aisle_width_m + 1.5, lot.second_y0_m + 0.5 * lot.second_width_m)};
    } else if (where < lot_start_prob) {
      // Along the second aisle towards the cross aisle: from another aisle.
      const double lane = draw(rng, level.start_lane);
      heading = symmetric(rng, deg_to_rad(level.start_heading_deg));
      center = {rng.uniform(-local.row_half_length_m + 3.0, lot.cross_x0_m - 3.0),
                lot.second_y0_m + (1.0 - lane) * lot.second_width_m};
    } else {
      const double along = draw(rng, level.start_along_m);
      const double lane = draw(rng, level.start_lane);
      heading = symmetric(rng, deg_to_rad(level.start_heading_deg));
      // start_along_m places the car's geometric centre relative to the slot centre.
      center = {along, lane * local.aisle_width_m};
    }
    local_start = {center.x - v.center_offset() * std::cos(heading),
                   center.y - v.center_offset() * std::sin(heading), heading};
    scene.start = place_pose(local_start);
    const double start_distance =
        std::hypot(local_start.x - local.target.x, local_start.y - local.target.y);
    if (!checker.collides(scene.start) && start_distance >= level.start_distance_m.min &&
        start_distance <= level.start_distance_m.max)
      break;
  }
  // The dead end: drawn last, in front of the start's foremost corner, so that the scenes of
  // levels without it keep every random draw they had before the field existed.
  if (level.aisle_end_prob > 0.0 && chance(rng, level.aisle_end_prob)) {
    double front_x = local_start.x;
    for (const Point2& corner : footprint.vertices_at(local_start))
      front_x = std::max(front_x, corner.x);
    const double wall_x = front_x + draw(rng, level.aisle_end_gap_m);
    const std::size_t first = builder.obstacles().size();
    builder.draw_fragments({{wall_x, 0.0}, {wall_x, local.aisle_width_m + 0.3}});
    place_obstacles(first);
  }
  // The sensor acts on everything drawn, last, from streams of its own.
  if (sensor_active(level)) {
    const ConvexRegion start_keep_out(footprint.vertices_at(scene.start), 0.2);
    const ConvexRegion target_keep_out(footprint.vertices_at(scene.target), kCarClearance_m);
    apply_sensor(scene.obstacles, level, key, target_keep_out, start_keep_out, &round_to_grid);
    scene.obstacle_points.clear();
    for (const Polyline& line : scene.obstacles)
      ::parkbench::detail::interpolate_polyline(line, loader.point_spacing_m,
                                                scene.obstacle_points);
  }
  return scene;
}

}  // namespace parkbench::generator
