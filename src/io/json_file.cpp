// JSON files: limits, "base" inheritance, atomic writes.
#include "parkbench/io/json_file.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::io {
namespace fs = std::filesystem;

nlohmann::json read_json_file(const fs::path& file) {
  return parse_json(read_file(file, kMaxJsonBytes), file.string());
}

void merge_json(nlohmann::json& base, const nlohmann::json& overrides) {
  if (!base.is_object() || !overrides.is_object()) {
    base = overrides;
    return;
  }
  for (auto it = overrides.begin(); it != overrides.end(); ++it) {
    auto found = base.find(it.key());
    if (found == base.end())
      base[it.key()] = it.value();
    else
      merge_json(*found, it.value());
  }
}

namespace {

// The nearest folder, from `naming_file`'s own upwards, that holds `relative`.
fs::path find_base(const fs::path& naming_file, const fs::path& relative) {
  if (relative.is_absolute()) return relative;
  for (fs::path dir = fs::absolute(naming_file).parent_path();; dir = dir.parent_path()) {
    const fs::path candidate = dir / relative;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate;
    if (dir == dir.root_path() || dir.empty()) break;
  }
  throw Error(naming_file.string() + ": base: '" + relative.string() +
              "' is not a file in this file's folder or any folder above it");
}

nlohmann::json read_chain(const fs::path& file, std::vector<fs::path>& chain) {
  const fs::path canonical = fs::weakly_canonical(fs::absolute(file));
  if (std::find(chain.begin(), chain.end(), canonical) != chain.end())
    throw Error(file.string() + ": base: the chain of base files comes back to this file");
  chain.push_back(canonical);
  nlohmann::json j = read_json_file(file);
  const auto base = j.is_object() ? j.find("base") : j.end();
  if (j.is_object() && base != j.end()) {
    if (!base->is_string() || base->get<std::string>().empty())
      throw Error(file.string() + ": base: must be a non-empty string (the path of a config file)");
    const fs::path base_file = find_base(file, base->get<std::string>());
    nlohmann::json merged = read_chain(base_file, chain);
    if (!merged.is_object())
      throw Error(base_file.string() + ": a base config must be a JSON object");
    j.erase(base);
    merge_json(merged, j);
    j = std::move(merged);
  }
  return j;
}

}  // namespace

nlohmann::json read_config_json(const fs::path& file) {
  std::vector<fs::path> chain;
  return read_chain(file, chain);
}

Error file_error(const fs::path& file, const Error& inner) {
  return Error(file.string() + ": " + inner.message());
}

void write_json_file(const nlohmann::json& j, const fs::path& file) {
  write_file_atomically(file, j.dump(2) + "\n");
}

}  // namespace parkbench::io
