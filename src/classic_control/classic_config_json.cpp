#include "parkbench/classic_control/classic_config_json.hpp"

#include <algorithm>

#include "parkbench/io/field_json.hpp"
#include "parkbench/io/json_file.hpp"

namespace parkbench::classic_control {

using nlohmann::json;

void to_json(json& j, const ClassicTrainConfig& value) { io::write_json(j, value); }

void from_json(const json& j, ClassicTrainConfig& v) {
  // The env decides which section the object may hold, so it is looked at first.
  std::string env = v.env;
  if (j.is_object() && j.contains("env")) {
    if (!j.at("env").is_string())
      throw io::key_error("classic/env", "expected a string, got " + io::short_dump(j.at("env")));
    env = j.at("env").get<std::string>();
  }
  if (std::find(env_names().begin(), env_names().end(), env) == env_names().end())
    throw io::key_error("classic/env", "unknown env \"" + env + "\" (known: cartpole, acrobot)");
  for (const std::string& other : env_names())
    if (other != env && j.is_object() && j.contains(other))
      throw io::key_error("classic/" + other,
                          "belongs to env '" + other + "', not to the chosen env '" + env + "'");
  io::read_json(j, v, "classic");  // runs ClassicTrainConfig::validate()
}

ClassicTrainConfig load_classic_config(const std::filesystem::path& file, const std::string& env) {
  ClassicTrainConfig config;
  config.env = env;
  const json j = parkbench::io::read_config_json(file);
  try {
    if (j.is_object() && j.contains("env") && j.at("env") != json(env))
      throw io::key_error("classic/env", j.at("env").dump() + " does not match --env " + env);
    parkbench::io::read_into(j, config);
  } catch (const Error& e) {
    throw parkbench::io::file_error(file, e);
  }
  return config;
}

}  // namespace parkbench::classic_control
