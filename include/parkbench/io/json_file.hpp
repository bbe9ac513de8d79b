#pragma once
// JSON files on disk: reading with the size and nesting limits of json_limits.hpp, config
// inheritance through a "base" key, and atomic writing.
//
// A config may name the file it starts from: {"base": "configs/generalist.json", "seed": 1} is
// the generalist recipe with another seed. So a variant is its differences, never a copy.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/io/field_json.hpp"

namespace parkbench::io {

//! Reads and parses one JSON file (limits of json_limits.hpp); errors name the file.
nlohmann::json read_json_file(const std::filesystem::path& file);

//! Reads a config file and resolves its "base" chain: the base is read first (recursively), then
//! this file's keys are merged over it. Objects merge key by key at every depth; any other value
//! (numbers, strings, arrays) replaces the base's. "base" is a path relative to the nearest folder,
//! from the naming file's own folder upwards, that holds it, so "configs/generalist.json" works
//! from anywhere in the repository. Throws parkbench::Error naming the file for a missing base, a
//! base that is not a string or a JSON object, and a cycle.
nlohmann::json read_config_json(const std::filesystem::path& file);

//! Merges `overrides` into `base` as read_config_json does (objects key by key, the rest replaced).
void merge_json(nlohmann::json& base, const nlohmann::json& overrides);

//! Writes `j` (2-space indented, final newline) atomically.
void write_json_file(const nlohmann::json& j, const std::filesystem::path& file);

//! `inner` with "file: " in front of its message.
Error file_error(const std::filesystem::path& file, const Error& inner);

//! Reads a config struct (any type with a JSON serializer) from a config file, its "base" chain
//! resolved; errors name the file and the key.
template <class T>
T load_config(const std::filesystem::path& file) {
  const nlohmann::json j = read_config_json(file);
  T value{};
  try {
    read_into(j, value);
  } catch (const Error& e) {
    throw file_error(file, e);
  }
  return value;
}

//! The config as JSON text (2-space indented, final newline).
template <class T>
std::string config_to_string(const T& value) {
  const nlohmann::json j = value;
  return j.dump(2) + "\n";
}

//! Writes a config struct as JSON, atomically.
template <class T>
void save_config(const T& value, const std::filesystem::path& file) {
  write_json_file(nlohmann::json(value), file);
}

}  // namespace parkbench::io
