#pragma once
// The scene generator's parameters: per family, named difficulty levels, each a plain struct of
// ranges (uniform draws) and probabilities. One JSON file holds them all (configs/generator.json
// is the committed default, equal to default_generator_config()).
//
// Geometry is described in the slot frame every family is built in: the aisle runs along +x,
// the row of slots lies below it (y < 0, slot mouths on y = 0), the target slot is centred on
// x = 0 and the driver arrives travelling along +x. The finished scene is mirrored (travel
// along -x: the slot on the driver's other side) and placed in the world with a random
// rotation and offset.
#include <cstdint>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "parkbench/core/vehicle.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/io/field_json.hpp"

namespace parkbench::generator {

//! A closed interval sampled uniformly; min == max gives a fixed value. JSON: [min, max].
struct Range {
  double min{0.0};
  double max{0.0};
};

struct LevelConfig {
  // The slot row.
  //! Perpendicular and angled: slot pitch across the cars (line to line); parallel: slot length
  //! along the aisle [m].
  Range slot_width_m{2.6, 3.0};
  //! Perpendicular and angled: slot depth along the cars; parallel: depth across the aisle [m].
  Range slot_depth_m{5.0, 5.6};
  Range slot_angle_deg{60.0, 60.0};  //!< angled family: angle between slot and aisle [deg]
  Range aisle_width_m{5.5, 7.5};     //!< free width from the slot mouths to the far side [m]
  int slots_per_side{4};             //!< slots on each side of the target along the row
  //! Gap between the target's footprint and the slot's back line (kerb side) [m].
  Range target_back_gap_m{0.2, 0.5};
  double target_offset_m{0.1};   //!< max lateral offset of the target in its slot [m]
  double target_angle_deg{1.5};  //!< max yaw of the target against the slot axis [deg]

  // Parked cars.
  double occupied_prob{0.85};          //!< each other slot holds a parked car
  double adjacent_occupied_prob{0.9};  //!< each of the target's two neighbour slots holds one
  Range car_length_m{4.3, 5.1};        //!< parked car length [m]
  Range car_width_m{1.75, 1.95};       //!< parked car width [m]
  double car_offset_m{0.2};        //!< max lateral offset of a parked car from its slot centre [m]
  double car_depth_offset_m{0.4};  //!< max shift of a parked car along its slot [m]
  double car_angle_deg{3.0};       //!< max yaw of a parked car against its slot [deg]

  // How outlines are drawn (ParkBench's contours are sensor fragments, not closed boxes).
  Range segment_length_m{0.3, 1.2};  //!< length of one drawn fragment [m]
  double gap_prob{0.25};             //!< after each fragment, probability of a gap
  Range gap_length_m{0.1, 0.4};      //!< length of a gap in an outline [m]
  double hidden_side_prob{0.6};      //!< a parked car's side away from the aisle is not drawn

  // Surroundings.
  double back_boundary_prob{0.6};  //!< a kerb, wall or fence along the slots' back line
  double back_fence_prob{0.3};     //!< that boundary is a dashed fence (else a solid line)
  double pillar_prob{0.15};        //!< a pillar at each slot-line end at the back
  Range pillar_size_m{0.4, 0.7};   //!< pillar edge [m]
  double far_row_prob{0.5};        //!< a facing row of parked cars across the aisle
  double far_wall_prob{0.4};       //!< else: a wall on the far side (else: open)

  // The start pose, relative to the target slot, travelling along the aisle.
  //! Along the aisle from the slot centre in the travel direction [m] (< 0: before the slot).
  Range start_along_m{-2.0, 7.0};
  Range start_lane{0.35, 0.65};     //!< rear axle's place across the aisle, fraction of its width
  double start_heading_deg{8.0};    //!< max deviation of the start heading from the aisle [deg]
  double reverse_travel_prob{0.5};  //!< travel along -x: mirrored scene (slot on the other side)
  //! A wall across the aisle ahead of the start: a dead end, as in most ParkBench scenes (the
  //! driver has stopped with a wall or car 2.2 m ahead of the bumper, median; docs/generator.md).
  double aisle_end_prob{0.0};
  Range aisle_end_gap_m{0.3, 4.5};  //!< free distance from the start's front bumper to it [m]
  //! The start's rear axle lies this far from the target's; the start is redrawn until it does
  //! (up to 32 draws, like a blocked start) [m].
  Range start_distance_m{0.0, 100.0};

  // A car park around the row (real_lot levels). Off by default, and each drawn only when on,
  // so that the levels without them keep every scene they had.
  //! The row is one of a car park's: past its +x end a cross aisle, beyond the far side a planted
  //! island, a second aisle and its row of cars; an outer wall with pillars.
  double lot_prob{0.0};
  Range cross_aisle_width_m{5.0, 8.0};   //!< free width of the aisle across the rows' ends [m]
  Range second_aisle_width_m{5.0, 8.0};  //!< free width of the aisle beyond the far side [m]
  Range island_width_m{0.8, 2.0};  //!< planted strips: beyond the far side, at the rows' ends [m]
  double bush_prob{0.5};           //!< a bush on each 3 m of island
  Range bush_radius_m{0.3, 1.0};   //!< mean radius of a bush's irregular outline [m]
  double outline_jitter_m{0.1};    //!< max wobble of the lot's kerbs, walls and pillars [m]
  //! With a lot: the start stands in the cross aisle, heading for the row's aisle (the driver
  //! comes round a corner).
  double start_cross_aisle_prob{0.0};
  //! With a lot: the start stands in the second aisle, heading for the cross aisle (the driver
  //! comes from another aisle).
  double start_second_aisle_prob{0.0};

  // The sensor: how the outlines reach the planner (each drawn from its own random stream).
  //! A parked car shows only what a sensor in the aisle sees: its end facing the aisle and the
  //! near part of both sides.
  double facing_outline_prob{0.0};
  Range facing_side_share{0.2, 0.6};  //!< that near part of a side, a share of the car's length
  //! > 0: every outline becomes sensor points this far apart, one polyline node each (what the
  //! noise and dropout act on); 0: the fragments as drawn [m].
  double sensor_spacing_m{0.0};
  double point_noise_m{0.0};       //!< sigma of each point's position noise, cut at 3 sigma [m]
  double point_dropout_prob{0.0};  //!< each point is missing (a gap in its outline)
  Range clutter_points{0.0, 0.0};  //!< stray points (reflections, kerb stones) near obstacles
  double clutter_radius_m{0.6};    //!< how far from an obstacle point a stray point lies [m]

  //! The Hybrid A* preset the solvability check runs on this level's scenes. "paper" (Appendix E,
  //! which sees obstacles within 25 m of the start only and shoots at every expansion) is what
  //! the discard rates in docs/generator.md were measured with; a car park's 40 m starts need
  //! "default", 20-100 times faster there.
  std::string check_hybrid_preset{"paper"};

  //! Throws parkbench::Error naming `owner`, the field and the value on a bad or impossible
  //! combination (slot narrower than the car, aisle too narrow to drive along, ...).
  void validate(Family family, const VehicleParams& vehicle, const std::string& owner) const;

  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.range("slot_width_m", self.slot_width_m);
    v.range("slot_depth_m", self.slot_depth_m);
    v.range("slot_angle_deg", self.slot_angle_deg);
    v.range("aisle_width_m", self.aisle_width_m);
    v.field("slots_per_side", self.slots_per_side);
    v.range("target_back_gap_m", self.target_back_gap_m);
    v.field("target_offset_m", self.target_offset_m);
    v.field("target_angle_deg", self.target_angle_deg);
    v.field("occupied_prob", self.occupied_prob);
    v.field("adjacent_occupied_prob", self.adjacent_occupied_prob);
    v.range("car_length_m", self.car_length_m);
    v.range("car_width_m", self.car_width_m);
    v.field("car_offset_m", self.car_offset_m);
    v.field("car_depth_offset_m", self.car_depth_offset_m);
    v.field("car_angle_deg", self.car_angle_deg);
    v.range("segment_length_m", self.segment_length_m);
    v.field("gap_prob", self.gap_prob);
    v.range("gap_length_m", self.gap_length_m);
    v.field("hidden_side_prob", self.hidden_side_prob);
    v.field("back_boundary_prob", self.back_boundary_prob);
    v.field("back_fence_prob", self.back_fence_prob);
    v.field("pillar_prob", self.pillar_prob);
    v.range("pillar_size_m", self.pillar_size_m);
    v.field("far_row_prob", self.far_row_prob);
    v.field("far_wall_prob", self.far_wall_prob);
    v.range("start_along_m", self.start_along_m);
    v.range("start_lane", self.start_lane);
    v.field("start_heading_deg", self.start_heading_deg);
    v.field("reverse_travel_prob", self.reverse_travel_prob);
    v.field("aisle_end_prob", self.aisle_end_prob);
    v.range("aisle_end_gap_m", self.aisle_end_gap_m);
    v.range("start_distance_m", self.start_distance_m);
    v.field("lot_prob", self.lot_prob);
    v.range("cross_aisle_width_m", self.cross_aisle_width_m);
    v.range("second_aisle_width_m", self.second_aisle_width_m);
    v.range("island_width_m", self.island_width_m);
    v.field("bush_prob", self.bush_prob);
    v.range("bush_radius_m", self.bush_radius_m);
    v.field("outline_jitter_m", self.outline_jitter_m);
    v.field("start_cross_aisle_prob", self.start_cross_aisle_prob);
    v.field("start_second_aisle_prob", self.start_second_aisle_prob);
    v.field("facing_outline_prob", self.facing_outline_prob);
    v.range("facing_side_share", self.facing_side_share);
    v.field("sensor_spacing_m", self.sensor_spacing_m);
    v.field("point_noise_m", self.point_noise_m);
    v.field("point_dropout_prob", self.point_dropout_prob);
    v.range("clutter_points", self.clutter_points);
    v.field("clutter_radius_m", self.clutter_radius_m);
    v.field("check_hybrid_preset", self.check_hybrid_preset);
  }
};

//! One family's levels; `default_level` is used when a request names none.
struct FamilyConfig {
  std::string default_level{"medium"};
  //! Reading a file: a level it names starts from the built-in level of that name when there is
  //! one (so a file may override single fields), else from the LevelConfig defaults.
  std::map<std::string, LevelConfig> levels;

  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("default_level", self.default_level);
    v.map("levels", self.levels);
  }
};

//! The solvability check: a scene is kept when Hybrid A* or the primitive expert parks it within
//! its expansion budget (a count, not a time, so the verdict is the same on every machine).
struct CheckConfig {
  int primitive_max_expansions{
      30'000};                       //!< the primitive expert's budget, tried second [expansions]
  int hybrid_max_expansions{5'000};  //!< Hybrid A*'s budget, tried first [expansions]

  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("primitive_max_expansions", self.primitive_max_expansions);
    v.field("hybrid_max_expansions", self.hybrid_max_expansions);
  }
};

struct GeneratorConfig {
  FamilyConfig rear_in;
  FamilyConfig head_in;
  FamilyConfig parallel;
  FamilyConfig angled;
  CheckConfig check;
  VehicleParams vehicle{};  //!< the ego car the scenes are sized and checked for

  const FamilyConfig& family(Family f) const;
  FamilyConfig& family(Family f);
  //! The level's parameters ("" = the family's default level); throws naming the known levels.
  const LevelConfig& level(Family f, const std::string& name) const;
  //! The resolved level name ("" -> default_level).
  std::string level_name(Family f, const std::string& name) const;
  //! Every level of every family, the check and the vehicle; throws on the first bad field.
  void validate() const;

  //! Reading a file starts from default_generator_config(): a file names only what it changes.
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.object("rear_in", self.rear_in);
    v.object("head_in", self.head_in);
    v.object("parallel", self.parallel);
    v.object("angled", self.angled);
    v.object("check", self.check);
    v.object("vehicle", self.vehicle);
  }
};

//! Throws parkbench::Error when `seed` lies in none of the reserved ranges.
void validate_seed(std::uint64_t seed);
//! "training", "validation" or "test": the reserved range holding `seed` (throws outside them).
const char* seed_purpose(std::uint64_t seed);

// JSON: LevelConfig, FamilyConfig and CheckConfig through their field tables alone
// (io/field_json.hpp); a GeneratorConfig object is read over the built-in config, not over an
// empty one, so that a file may name only the keys it changes.
void to_json(nlohmann::json& j, const GeneratorConfig& value);
void from_json(const nlohmann::json& j, GeneratorConfig& value);
//! The config as JSON text, as configs/generator.json holds it.
std::string generator_config_to_string(const GeneratorConfig& value);

}  // namespace parkbench::generator

namespace parkbench::io {
template <>
struct CustomJson<generator::GeneratorConfig> : std::true_type {};
}  // namespace parkbench::io
