#pragma once
// What the generator's defaults are matched to: per-scene measurements that apply the same way
// to ParkBench's logged scenes and to generated ones (docs/generator.md compares the two).
#include <string>
#include <vector>

#include "parkbench/core/scenario.hpp"
#include "parkbench/core/vehicle.hpp"

namespace parkbench::generator {

//! Measured in the target's frame (rear axle at the origin, +x along the target heading), on the
//! obstacle points as loaded (the target footprint already cleared). NaN where nothing bounds it.
struct SceneStats {
  //! Free gap across the parked car: nearest obstacle point left plus nearest right, among the
  //! points beside the car's length, each side searched up to 6 m [m].
  double slot_width_m{0.0};
  //! Free distance straight ahead of the parked car's front bumper, within its width, up to
  //! 20 m: for a rear-in target the rest of the slot plus the aisle [m].
  double free_ahead_m{0.0};
  double start_distance_m{0.0};    //!< rear axle start to target [m]
  double heading_change_deg{0.0};  //!< |start heading - target heading| [deg], in [0, 180]
  double start_ahead_m{0.0};       //!< start rear axle along the target heading [m]
  double start_lateral_m{0.0};     //!< start rear axle across the target heading (|y|) [m]
  double points{0.0};              //!< obstacle points after loading
  //! Free distance straight ahead of the *start's* front bumper, within the car's width, up to
  //! 20 m: how far the driver can go on before a wall or car (the dead end) [m].
  double start_free_ahead_m{0.0};
  //! Free width across the *start*: nearest obstacle point left plus nearest right, among the
  //! points beside the car's length, each side searched up to 10 m: the aisle's width where the
  //! driver starts [m].
  double start_free_across_m{0.0};
  double obstacles{0.0};  //!< obstacle polylines (contours or sensor fragments)
  //! Median length of one obstacle polyline: short sensor fragments or whole outlines [m].
  double outline_length_m{0.0};
  //! Share of polylines that close on themselves (last node on the first, within 1 cm): 1 for
  //! complete outlines (TPCAP's polygons), near 0 for sensor fragments.
  double closed_share{0.0};
  //! Median distance from an obstacle point to its nearest other point, up to 1 m: the spacing
  //! of the points an observation sees [m].
  double point_spacing_m{0.0};
  //! Distance from the parked car's footprint to the nearest obstacle: the room a drive into
  //! the slot has for its last centimetres (core/clearance.hpp) [m].
  double target_clearance_m{0.0};
  double start_clearance_m{0.0};  //!< the same at the start [m]
};

SceneStats measure_scene(const Scenario& scene, const VehicleParams& vehicle = {});

//! The names of SceneStats' fields, in order, and a field by index (for tables and plots).
const std::vector<std::string>& scene_stat_names();
double scene_stat(const SceneStats& stats, std::size_t field);

}  // namespace parkbench::generator
