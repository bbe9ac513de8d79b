#pragma once
// JSON (de)serialisation of every config struct, in one place (nlohmann's to_json / from_json
// convention, so `json j = cfg;` and `j.get<EnvConfig>()` work).
//
// Conventions of the JSON form:
//  - Keys are the C++ field names, except that angles are written in DEGREES under a "_deg"
//    key: VehicleParams::max_steer_rad <-> "max_steer_deg", EnvConfig::goal_heading_tol_rad <->
//    "goal_heading_tol_deg". Every other unit is the one of the field's suffix (_m, _s, _mps).
//  - Reading: a missing key keeps the struct's default; an unknown key is an error naming the
//    key and its path (catches typos such as "max_stear_deg"); a wrong type is an error; the
//    struct's validate() runs last. Errors read "config key 'env/vehicle/max_stear_deg': ...".
//
// The structs below have field tables (core/field_table.hpp); their functions are the generic
// io::write_json / read_json (io/field_json.hpp), one line each in
// src/config/field_tables_json.cpp. The generator's and classic-control configs have field tables
// too, with their JSON functions in their own modules; suite files are read with the same reader
// (io::detail::JsonReader), so every config error has the one form above.
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "parkbench/core/actions.hpp"
#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/ompl_planner.hpp"
#include "parkbench/planners/primitive_search.hpp"

namespace parkbench {

void to_json(nlohmann::json& j, const VehicleParams& value);
void from_json(const nlohmann::json& j, VehicleParams& value);
void to_json(nlohmann::json& j, const ActionSet& value);
void from_json(const nlohmann::json& j, ActionSet& value);
void to_json(nlohmann::json& j, const CollisionConfig& value);
void from_json(const nlohmann::json& j, CollisionConfig& value);
void to_json(nlohmann::json& j, const LoaderConfig& value);
void from_json(const nlohmann::json& j, LoaderConfig& value);
void to_json(nlohmann::json& j, const RewardConfig& value);
void from_json(const nlohmann::json& j, RewardConfig& value);
void to_json(nlohmann::json& j, const ObservationConfig& value);
void from_json(const nlohmann::json& j, ObservationConfig& value);
void to_json(nlohmann::json& j, const EnvConfig& value);
void from_json(const nlohmann::json& j, EnvConfig& value);

namespace detail {

//! A config file with its "base" chain resolved (io::read_config_json).
nlohmann::json read_json_file(const std::filesystem::path& file);
//! Prefixes "file: " to a config error message.
Error file_error(const std::filesystem::path& file, const Error& inner);

}  // namespace detail

namespace io {

//! Reads a config struct from a JSON file; errors name the file and the key.
template <class T>
T load_config(const std::filesystem::path& file) {
  const nlohmann::json j = detail::read_json_file(file);
  T value{};
  try {
    from_json(j, value);
  } catch (const Error& e) {
    throw detail::file_error(file, e);
  }
  return value;
}

//! The config as JSON text (2-space indented).
template <class T>
std::string config_to_string(const T& value) {
  nlohmann::json j;
  to_json(j, value);
  return j.dump(2) + "\n";
}

//! Writes a config struct as JSON, atomically.
template <class T>
void save_config(const T& value, const std::filesystem::path& file) {
  nlohmann::json j;
  to_json(j, value);
  write_json_file(j, file);
}

}  // namespace io
}  // namespace parkbench

// Hybrid A* (src/config/planners_json.cpp). Reading also accepts "preset": a name of
// HybridAStarConfig::preset(), applied before the other keys.
namespace parkbench {
void to_json(nlohmann::json& j, const HybridAStarConfig& value);
void from_json(const nlohmann::json& j, HybridAStarConfig& value);
void to_json(nlohmann::json& j, const PrimitiveSearchConfig& value);
void from_json(const nlohmann::json& j, PrimitiveSearchConfig& value);
//! OMPL planners: "algorithm" is the registry's suffix (set by it), "heading_tol_deg" in degrees.
void to_json(nlohmann::json& j, const OmplPlannerConfig& value);
void from_json(const nlohmann::json& j, OmplPlannerConfig& value);
}  // namespace parkbench

// ---- rl (src/config/rl_json.cpp) ----
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/learned/rl_search.hpp"
#include "parkbench/rl/network_config.hpp"
#include "parkbench/rl/ppo_config.hpp"
#include "parkbench/rl/train_config.hpp"

namespace parkbench {
void to_json(nlohmann::json& j, const ActionChunkingConfig& value);
void from_json(const nlohmann::json& j, ActionChunkingConfig& value);
void to_json(nlohmann::json& j, const CurriculumStage& value);
void from_json(const nlohmann::json& j, CurriculumStage& value);
void to_json(nlohmann::json& j, const RolloutConfig& value);
void from_json(const nlohmann::json& j, RolloutConfig& value);
void to_json(nlohmann::json& j, const CurriculumConfig& value);
void from_json(const nlohmann::json& j, CurriculumConfig& value);
void to_json(nlohmann::json& j, const RlPlannerConfig& value);
void from_json(const nlohmann::json& j, RlPlannerConfig& value);
void to_json(nlohmann::json& j, const RlSearchConfig& value);
void from_json(const nlohmann::json& j, RlSearchConfig& value);
void to_json(nlohmann::json& j, const AutoCurriculumConfig& value);
void from_json(const nlohmann::json& j, AutoCurriculumConfig& value);
namespace rl {
void to_json(nlohmann::json& j, const GeneratedScenes& value);
void from_json(const nlohmann::json& j, GeneratedScenes& value);
void to_json(nlohmann::json& j, const SceneSources& value);
void from_json(const nlohmann::json& j, SceneSources& value);
void to_json(nlohmann::json& j, const ValidationConfig& value);
void from_json(const nlohmann::json& j, ValidationConfig& value);
void to_json(nlohmann::json& j, const ExpertConfig& value);
void from_json(const nlohmann::json& j, ExpertConfig& value);
void to_json(nlohmann::json& j, const DaggerConfig& value);
void from_json(const nlohmann::json& j, DaggerConfig& value);
void to_json(nlohmann::json& j, const NetworkConfig& value);
void from_json(const nlohmann::json& j, NetworkConfig& value);
void to_json(nlohmann::json& j, const PpoConfig& value);
void from_json(const nlohmann::json& j, PpoConfig& value);
void to_json(nlohmann::json& j, const TrainConfig& value);
void from_json(const nlohmann::json& j, TrainConfig& value);
}  // namespace rl
}  // namespace parkbench
