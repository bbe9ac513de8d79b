#include "eval_sweep.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::cli {

namespace {

std::vector<SweepSetting> read_settings(const nlohmann::json& list, const std::string& file) {
  std::vector<SweepSetting> settings;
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

double finite(const nlohmann::json& value, const std::string& where) {
  if (!value.is_number()) throw Error(where + ": expected a number, got " + value.dump());
  return parse_double(where, value.dump());
}

std::vector<SweepPerturbation> read_perturbations(const nlohmann::json& list,
                                                  const std::string& file) {
  std::vector<SweepPerturbation> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = file + ": perturbations[" + std::to_string(i) + "]";
    const nlohmann::json& entry = list[i];
    if (!entry.is_object()) throw Error(where + ": expected an object");
    SweepPerturbation p;
    std::string start_flag, noise_flag, keep_flag;  // in parkbench_eval's order, not the file's
    for (const auto& [key, value] : entry.items()) {
      const std::string at = where + "/" + key;
      if (key == "label") {
        if (!value.is_string()) throw Error(at + ": expected a string, got " + value.dump());
        p.label = value.get<std::string>();
      } else if (key == "perturb_start") {
        const std::string text = value.is_string() ? value.get<std::string>() : "";
        const auto comma = text.find(',');
        if (comma == std::string::npos)
          throw Error(at + ": expected \"M,DEG\", got " + value.dump());
        p.perturbation.start_position_m = parse_double(at, text.substr(0, comma));
        p.perturbation.start_heading_deg = parse_double(at, text.substr(comma + 1));
        start_flag = "--perturb-start " + text;
      } else if (key == "point_noise") {
        p.perturbation.point_noise_sigma_m = finite(value, at);
        noise_flag = "--point-noise " + value.dump();
      } else if (key == "keep_points") {
        p.perturbation.keep_fraction = finite(value, at);
        keep_flag = "--keep-points " + value.dump();
      } else if (key == "repeat") {
        if (!value.is_number_integer() || value.get<long>() < 1 || value.get<long>() > 1000)
          throw Error(at + ": expected an integer in [1, 1000], got " + value.dump());
        p.repeat = value.get<int>();
      } else {
        throw Error(where + ": unknown key '" + key +
                    "' (known: label, perturb_start, point_noise, keep_points, repeat)");
      }
    }
    if (p.label.empty()) throw Error(where + "/label: missing or empty");
    try {
      p.perturbation.validate();
    } catch (const Error& e) {
      throw Error(where + ": " + e.message());
    }
    if (p.repeat > 1 && !p.perturbation.active())
      throw Error(where + "/repeat: without a perturbation every repeat is the same run");
    for (const std::string& f : {start_flag, noise_flag, keep_flag})
      if (!f.empty()) p.flags += (p.flags.empty() ? "" : " ") + f;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

Sweep load_sweep(const std::string& file) {
  const nlohmann::json document = io::parse_json(io::read_file(file, io::kMaxJsonBytes), file);
  if (!document.is_object() || !document.contains("settings") || !document["settings"].is_array() ||
      document["settings"].empty())
    throw Error(file +
                ": expected {\"settings\": [{\"label\": ..}, ...]} with at least one setting");
  for (const auto& [key, value] : document.items())
    if (key != "settings" && key != "perturbations")
      throw Error(file + ": unknown key '" + key + "' (known: settings, perturbations)");
  Sweep sweep;
  sweep.settings = read_settings(document["settings"], file);
  if (document.contains("perturbations")) {
    const nlohmann::json& list = document["perturbations"];
    if (!list.is_array() || list.empty())
      throw Error(file + ": perturbations: expected a non-empty array");
    sweep.perturbations = read_perturbations(list, file);
  }
  return sweep;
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

std::string format_sweep_grid(const Sweep& sweep,
                              const std::vector<std::vector<SweepCell>>& cells) {
  std::string out = "| perturbation | flags |";
  for (const SweepSetting& s : sweep.settings) out += " " + s.label + " |";
  out += "\n|---|---|";
  for (std::size_t i = 0; i < sweep.settings.size(); ++i) out += "---:|";
  out += "\n";
  for (std::size_t p = 0; p < sweep.perturbations.size(); ++p) {
    const SweepPerturbation& perturbation = sweep.perturbations[p];
    out += "| " + perturbation.label + " | " +
           (perturbation.flags.empty() ? "" : "`" + perturbation.flags + "`") + " |";
    for (const SweepCell& cell : cells[p]) {
      std::size_t total = 0;
      std::string counts;
      for (const std::size_t k : cell.successes) {
        counts += (counts.empty() ? "" : ", ") + std::to_string(k);
        total += k;
      }
      const std::size_t cases = cell.cases_per_seed * cell.successes.size();
      char rate[32];
      std::snprintf(rate, sizeof rate, "%.1f", cases ? 100.0 * total / cases : 0.0);
      out += " " + counts + " of " + std::to_string(cell.cases_per_seed) + " (" + rate + " %) |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace parkbench::cli
