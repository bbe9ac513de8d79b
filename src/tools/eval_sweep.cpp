#include "eval_sweep.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "parkbench/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::cli {

std::vector<SweepSetting> load_sweep(const std::string& file) {
  const nlohmann::json document = io::parse_json(io::read_file(file, io::kMaxJsonBytes), file);
  if (!document.is_object() || !document.contains("settings") || !document["settings"].is_array() ||
      document["settings"].empty())
    throw Error(file +
                ": expected {\"settings\": [{\"label\": ..}, ...]} with at least one setting");
  for (const auto& [key, value] : document.items())
    if (key != "settings") throw Error(file + ": unknown key '" + key + "' (known: settings)");
  std::vector<SweepSetting> settings;
  const nlohmann::json& list = document["settings"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = file + ": settings[" + std::to_string(i) + "]";
    const nlohmann::json& entry = list[i];
    if (!entry.is_object()) throw Error(where + ": expected an object");
    SweepSetting s;
    for (const auto& [key, value] : entry.items()) {
      if (key != "label" && key != "preset" && key != "set")
        throw Error(where + ": unknown key '" + key + "' (known: label, preset, set)");
      if (!value.is_string())
        throw Error(where + "/" + key + ": expected a string, got " + value.dump());
      const std::string text = value.get<std::string>();
      if (key == "label") s.label = text;
      if (key == "preset") s.preset = text;
      if (key == "set") s.set = text;
    }
    if (s.label.empty()) throw Error(where + "/label: missing or empty");
    settings.push_back(std::move(s));
  }
  return settings;
}

std::string format_sweep_table(const std::vector<SweepRow>& rows) {
  std::string out =
      "| setting | success | time (ms) | distance (m) | pivots |\n"
      "|---|---:|---:|---:|---:|\n";
  for (const SweepRow& row : rows) {
    const eval::Summary& s = row.summary;
    auto mean = [&](double value, const char* format) {
      if (s.successes == 0) return std::string("-");
      char text[64];
      std::snprintf(text, sizeof text, format, value);
      return std::string(text);
    };
    out += "| " + row.label + " | " + std::to_string(s.successes) + "/" + std::to_string(s.n) +
           " | " + mean(1000.0 * s.mean_time_s, "%.1f") + " | " + mean(s.mean_distance_m, "%.1f") +
           " | " + mean(s.mean_pivots, "%.2f") + " |\n";
  }
  return out;
}

}  // namespace parkbench::cli
