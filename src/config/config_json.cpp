// The shared machinery of config (de)serialisation: typed key reads and unknown-key checks.
#include "parkbench/config/config_json.hpp"

#include <algorithm>
#include <cmath>

#include "parkbench/config/field_json.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::detail {
using config::short_dump;
namespace {
constexpr const char* kKeyPrefix = "[parkbench] config key '";
}  // namespace

ConfigReader::ConfigReader(const nlohmann::json& object, std::string owner)
    : object_(object), owner_(std::move(owner)) {
  if (!object_.is_object())
    throw Error(owner_ + ": expected a JSON object, got " + short_dump(object_));
}

const nlohmann::json* ConfigReader::take(const char* key) {
  known_.emplace_back(key);  // every key asked for is a valid one, present or not
  const auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

Error ConfigReader::type_error(const char* key, const char* expected,
                               const nlohmann::json& got) const {
  return Error(std::string("config key '") + key + "' (" + owner_ + "): expected " + expected +
               ", got " + short_dump(got));
}

Error ConfigReader::nested_error(const char* key, const Error& inner) {
  const std::string message = inner.what();
  const std::string prefix = kKeyPrefix;
  if (message.rfind(prefix, 0) == 0)
    return Error("config key '" + std::string(key) + "/" + message.substr(prefix.size()));
  return Error("config key '" + std::string(key) + "': " + inner.message());
}

void ConfigReader::read(const char* key, double& field) {
  const nlohmann::json* value = take(key);
  if (!value) return;
  if (!value->is_number() || !std::isfinite(value->get<double>()))
    throw type_error(key, "a finite number", *value);
  field = value->get<double>();
}

void ConfigReader::read(const char* key, int& field) {
  const nlohmann::json* value = take(key);
  if (!value) return;
  if (!value->is_number_integer()) throw type_error(key, "an integer", *value);
  const auto wide = value->get<long long>();
  if (wide < -2147483647LL || wide > 2147483647LL)
    throw type_error(key, "a 32-bit integer", *value);
  field = static_cast<int>(wide);
}

void ConfigReader::read(const char* key, bool& field) {
  const nlohmann::json* value = take(key);
  if (!value) return;
  if (!value->is_boolean()) throw type_error(key, "true or false", *value);
  field = value->get<bool>();
}

void ConfigReader::read(const char* key, std::string& field) {
  const nlohmann::json* value = take(key);
  if (!value) return;
  if (!value->is_string()) throw type_error(key, "a string", *value);
  field = value->get<std::string>();
}

void ConfigReader::read_deg(const char* key, double& field_rad) {
  double deg = rad_to_deg(field_rad);
  const bool present = object_.contains(key);
  read(key, deg);
  if (present) field_rad = deg_to_rad(deg);
}

void ConfigReader::finish() const {
  for (const auto& [key, value] : object_.items()) {
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string known;
    for (const auto& k : known_) known += (known.empty() ? "" : ", ") + k;
    throw Error("config key '" + key + "' (" + owner_ + "): unknown key; known keys: " + known);
  }
}

nlohmann::json read_json_file(const std::filesystem::path& file) {
  return io::parse_json(io::read_file(file, io::kMaxJsonBytes), file.string());
}

Error file_error(const std::filesystem::path& file, const Error& inner) {
  return Error(file.string() + ": " + inner.message());
}

}  // namespace parkbench::detail

namespace parkbench::io {
void write_json_file(const nlohmann::json& j, const std::filesystem::path& file) {
  write_file_atomically(file, j.dump(2) + "\n");
}
}  // namespace parkbench::io
