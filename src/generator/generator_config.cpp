// The generator config: defaults, validation and its JSON form (conventions of
// io/field_json.hpp: a missing key keeps the default, an unknown key is an error naming it).
#include "parkbench/generator/generator_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "parkbench/core/detail/require.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/field_json.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/planners/hybrid_astar.hpp"

namespace parkbench::generator {

using nlohmann::json;

namespace {

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string range_text(const Range& r) {
  std::ostringstream out;
  out << "[" << r.min << ", " << r.max << "]";
  return out.str();
}

using ::parkbench::detail::require;

void require_range(const Range& r, const std::string& owner, const char* field, double lo,
                   double hi) {
  const bool ok =
      std::isfinite(r.min) && std::isfinite(r.max) && r.min <= r.max && r.min >= lo && r.max <= hi;
  std::ostringstream reason;
  reason << "must be [min, max] with " << lo << " <= min <= max <= " << hi;
  require(ok, owner, field, range_text(r), reason.str());
}

void require_value(double v, const std::string& owner, const char* field, double lo, double hi) {
  std::ostringstream value, reason;
  value << v;
  reason << "must be in [" << lo << ", " << hi << "]";
  require(std::isfinite(v) && v >= lo && v <= hi, owner, field, value.str(), reason.str());
}

void require_prob(double p, const std::string& owner, const char* field) {
  require_value(p, owner, field, 0.0, 1.0);
}

}  // namespace

// ---- validation --------------------------------------------------------------------------------

void LevelConfig::validate(Family family, const VehicleParams& vehicle,
                           const std::string& owner) const {
  require_range(slot_width_m, owner, "slot_width_m", 0.0, 20.0);
  require_range(slot_depth_m, owner, "slot_depth_m", 0.0, 20.0);
  require_range(slot_angle_deg, owner, "slot_angle_deg", 30.0, 90.0);
  require_range(aisle_width_m, owner, "aisle_width_m", 0.0, 30.0);
  require_value(slots_per_side, owner, "slots_per_side", 0, 16);
  require_range(target_back_gap_m, owner, "target_back_gap_m", 0.05, 5.0);
  require_value(target_offset_m, owner, "target_offset_m", 0.0, 2.0);
  require_value(target_angle_deg, owner, "target_angle_deg", 0.0, 10.0);
  require_prob(occupied_prob, owner, "occupied_prob");
  require_prob(adjacent_occupied_prob, owner, "adjacent_occupied_prob");
  require_range(car_length_m, owner, "car_length_m", 2.0, 8.0);
  require_range(car_width_m, owner, "car_width_m", 1.0, 3.0);
  require_value(car_offset_m, owner, "car_offset_m", 0.0, 2.0);
  require_value(car_depth_offset_m, owner, "car_depth_offset_m", 0.0, 2.0);
  require_value(car_angle_deg, owner, "car_angle_deg", 0.0, 15.0);
  require_range(segment_length_m, owner, "segment_length_m", 0.05, 20.0);
  require_prob(gap_prob, owner, "gap_prob");
  require_range(gap_length_m, owner, "gap_length_m", 0.0, 2.0);
  require_prob(hidden_side_prob, owner, "hidden_side_prob");
  require_prob(back_boundary_prob, owner, "back_boundary_prob");
  require_prob(back_fence_prob, owner, "back_fence_prob");
  require_prob(pillar_prob, owner, "pillar_prob");
  require_range(pillar_size_m, owner, "pillar_size_m", 0.1, 2.0);
  require_prob(far_row_prob, owner, "far_row_prob");
  require_prob(far_wall_prob, owner, "far_wall_prob");
  require_range(start_along_m, owner, "start_along_m", -45.0, 45.0);
  require_range(start_lane, owner, "start_lane", 0.0, 1.0);
  require_value(start_heading_deg, owner, "start_heading_deg", 0.0, 45.0);
  require_prob(reverse_travel_prob, owner, "reverse_travel_prob");
  require_prob(aisle_end_prob, owner, "aisle_end_prob");
  require_range(aisle_end_gap_m, owner, "aisle_end_gap_m", 0.1, 20.0);
  require_range(start_distance_m, owner, "start_distance_m", 0.0, 100.0);
  require_prob(lot_prob, owner, "lot_prob");
  require_range(cross_aisle_width_m, owner, "cross_aisle_width_m", 3.0, 20.0);
  require_range(second_aisle_width_m, owner, "second_aisle_width_m", 3.0, 20.0);
  require_range(island_width_m, owner, "island_width_m", 0.3, 10.0);
  require_prob(bush_prob, owner, "bush_prob");
  require_range(bush_radius_m, owner, "bush_radius_m", 0.1, 3.0);
  require_value(outline_jitter_m, owner, "outline_jitter_m", 0.0, 0.5);
  require_prob(start_cross_aisle_prob, owner, "start_cross_aisle_prob");
  require_prob(start_second_aisle_prob, owner, "start_second_aisle_prob");
  require(start_cross_aisle_prob + start_second_aisle_prob <= 1.0, owner,
          "start_cross_aisle_prob + start_second_aisle_prob",
          number_text(start_cross_aisle_prob + start_second_aisle_prob), "must be <= 1");
  require_prob(facing_outline_prob, owner, "facing_outline_prob");
  require_range(facing_side_share, owner, "facing_side_share", 0.0, 1.0);
  require_value(sensor_spacing_m, owner, "sensor_spacing_m", 0.0, 2.0);
  require(sensor_spacing_m == 0.0 || sensor_spacing_m >= 0.02, owner, "sensor_spacing_m",
          number_text(sensor_spacing_m), "must be 0 (off) or >= 0.02");
  require_value(point_noise_m, owner, "point_noise_m", 0.0, 0.3);
  require_prob(point_dropout_prob, owner, "point_dropout_prob");
  // Noise and dropout act on sensor points; without them there are none to act on.
  require((point_noise_m == 0.0 && point_dropout_prob == 0.0) || sensor_spacing_m > 0.0, owner,
          "sensor_spacing_m", number_text(sensor_spacing_m),
          "must be > 0 when point_noise_m or point_dropout_prob is");
  require_range(clutter_points, owner, "clutter_points", 0.0, 1000.0);
  require_value(clutter_radius_m, owner, "clutter_radius_m", 0.0, 5.0);
  {
    const std::vector<std::string> presets = HybridAStarConfig::preset_names();
    std::string known;
    for (const std::string& name : presets) known += (known.empty() ? "" : ", ") + name;
    require(std::find(presets.begin(), presets.end(), check_hybrid_preset) != presets.end(), owner,
            "check_hybrid_preset", "'" + check_hybrid_preset + "'", "is not one of " + known);
  }

  // Impossible combinations, checked for the worst case of every range.
  if (family == Family::Parallel) {
    const double need = vehicle.length + 0.3;
    require(slot_width_m.min >= need, owner, "slot_width_m", range_text(slot_width_m),
            "slot shorter than the car: a parallel slot must be at least the car's length + "
            "0.3 m = " +
                number_text(need) + " m long");
    require(slot_depth_m.min >= vehicle.width, owner, "slot_depth_m", range_text(slot_depth_m),
            "slot narrower than the car: a parallel slot must be at least the car's width deep");
  } else {
    // Parked neighbours are pushed aside until they clear the target, so the slot itself
    // only has to hold the car.
    require(
        slot_width_m.min >= vehicle.width + 0.1, owner, "slot_width_m", range_text(slot_width_m),
        "slot narrower than the car: the slot pitch must be at least the car's width + 0.1 m = " +
            number_text(vehicle.width + 0.1) + " m");
    require(slot_depth_m.min >= target_back_gap_m.max + 0.5 * vehicle.length, owner, "slot_depth_m",
            range_text(slot_depth_m),
            "slot too shallow: at least half the car must lie inside the slot");
  }
  const double min_aisle = vehicle.width + 1.0;
  require(aisle_width_m.min >= min_aisle, owner, "aisle_width_m", range_text(aisle_width_m),
          "aisle too narrow for any manoeuvre: the car needs its width + 1 m = " +
              number_text(min_aisle) + " m to drive along it");
}

const FamilyConfig& GeneratorConfig::family(Family f) const {
  switch (f) {
    case Family::RearIn:
      return rear_in;
    case Family::HeadIn:
      return head_in;
    case Family::Parallel:
      return parallel;
    case Family::Angled:
      return angled;
  }
  return rear_in;
}

FamilyConfig& GeneratorConfig::family(Family f) {
  return const_cast<FamilyConfig&>(static_cast<const GeneratorConfig&>(*this).family(f));
}

std::string GeneratorConfig::level_name(Family f, const std::string& name) const {
  return name.empty() ? family(f).default_level : name;
}

const LevelConfig& GeneratorConfig::level(Family f, const std::string& name) const {
  const FamilyConfig& fam = family(f);
  const std::string resolved = level_name(f, name);
  const auto it = fam.levels.find(resolved);
  if (it == fam.levels.end()) {
    std::string known;
    for (const auto& entry : fam.levels) known += (known.empty() ? "" : ", ") + entry.first;
    throw Error(std::string("generator: unknown level '") + resolved + "' of family " +
                to_string(f) + "; known levels: " + known);
  }
  return it->second;
}

void GeneratorConfig::validate() const {
  vehicle.validate();
  require_value(check.primitive_max_expansions, "GeneratorConfig.check", "primitive_max_expansions",
                0, 1e8);
  require_value(check.hybrid_max_expansions, "GeneratorConfig.check", "hybrid_max_expansions", 0,
                1e8);
  require(check.primitive_max_expansions > 0 || check.hybrid_max_expansions > 0, "GeneratorConfig",
          "check", "{0, 0}", "at least one planner needs a budget > 0");
  for (const Family f : {Family::RearIn, Family::HeadIn, Family::Parallel, Family::Angled}) {
    const FamilyConfig& fam = family(f);
    const std::string owner = std::string("GeneratorConfig.") + to_string(f);
    require(!fam.levels.empty(), owner, "levels", "{}", "a family needs at least one level");
    require(fam.levels.count(fam.default_level) == 1, owner, "default_level",
            "'" + fam.default_level + "'", "names no level of the family");
    for (const auto& [name, level] : fam.levels) level.validate(f, vehicle, owner + "." + name);
  }
}

// ---- JSON: the field tables of the header --------------------------------------------------

void to_json(json& j, const GeneratorConfig& value) { io::write_json(j, value); }
void from_json(const json& j, GeneratorConfig& value) {
  value = default_generator_config();
  io::read_json(j, value);  // runs GeneratorConfig::validate()
}

std::string generator_config_to_string(const GeneratorConfig& value) {
  json j;
  to_json(j, value);
  return j.dump(2) + "\n";
}

GeneratorConfig load_generator_config(const std::filesystem::path& file) {
  const json j = parkbench::io::read_config_json(file);
  GeneratorConfig config;
  try {
    from_json(j, config);
  } catch (const Error& e) {
    throw parkbench::io::file_error(file, e);
  }
  return config;
}

}  // namespace parkbench::generator
