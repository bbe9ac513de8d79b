#pragma once
// Named presets of a config with a field table, kept as data: each a name and the JSON keys it
// sets on the defaults. One reader for every such table, so that a preset means the same as the
// same keys in a config file.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/io/field_json.hpp"

namespace parkbench::io {

struct ConfigPreset {
  const char* name;
  const char* json;  //!< the keys it sets on the defaults
};

//! The names of `table`, in order.
template <std::size_t N>
std::vector<std::string> preset_names(const ConfigPreset (&table)[N]) {
  std::vector<std::string> names;
  for (const ConfigPreset& p : table) names.emplace_back(p.name);
  return names;
}

//! T's defaults with preset `name` of `table` applied, field by field and without validate():
//! a preset lacks what only a user gives, such as a policy file. Throws parkbench::Error naming
//! `owner` and the known names on an unknown one.
template <class T, std::size_t N>
T apply_preset(const ConfigPreset (&table)[N], const std::string& name, const char* owner) {
  for (const ConfigPreset& p : table) {
    if (name != p.name) continue;
    T c;
    const nlohmann::json settings = nlohmann::json::parse(p.json);
    detail::JsonReader reader(settings, "");
    T::fields(c, reader);
    reader.finish();
    return c;
  }
  std::string known;
  for (const std::string& n : preset_names(table)) known += (known.empty() ? "" : ", ") + n;
  throw Error(std::string(owner) + ": unknown preset '" + name + "' (known: " + known + ")");
}

}  // namespace parkbench::io
