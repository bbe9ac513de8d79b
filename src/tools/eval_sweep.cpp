#include "eval_sweep.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "eval_flags.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/field_json.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::cli {

namespace {

using io::join_path;
using io::key_error;

//! The rows of the sweep's array `name`: each row's "label" (not empty, and unlike those before
//! it: rows are told apart by their labels alone, as a suite's set names), then
//! read_fields(reader, path, row) reads the rest.
template <class Row, class ReadFields>
std::vector<Row> read_rows(const nlohmann::json& list, const char* name, ReadFields read_fields) {
  std::vector<Row> rows;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = join_path(name, std::to_string(i));
    io::detail::JsonReader r(list[i], path);
    Row row;
    r.required("label", row.label, "the row's name");
    if (row.label.empty()) throw key_error(join_path(path, "label"), "empty");
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (rows[k].label == row.label)
        throw key_error(join_path(path, "label"), "'" + row.label + "' repeats " + name + "[" +
                                                      std::to_string(k) + "]'s label");
    read_fields(r, path, row);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<SweepSetting> read_settings(const nlohmann::json& list) {
  return read_rows<SweepSetting>(
      list, "settings", [](io::detail::JsonReader& r, const std::string&, SweepSetting& s) {
        r.optional("preset", s.preset);
        r.optional("set", s.set);
        int stage = 0;  // not given; 0 itself is out of range
        r.field_in("spawn_stage", stage, 1, max_spawn_stage());
        if (stage > 0) s.spawn_stage = stage;
        r.finish();
      });
}

std::vector<SweepPerturbation> read_perturbations(const nlohmann::json& list) {
  return read_rows<SweepPerturbation>(
      list, "perturbations",
      [](io::detail::JsonReader& r, const std::string& path, SweepPerturbation& p) {
        // The flags in parkbench_eval's order, not the file's.
        std::optional<std::string> start;
        r.optional("perturb_start", start);
        if (start) {
          const std::string at = join_path(path, "perturb_start");
          const auto comma = start->find(',');
          if (comma == std::string::npos)
            throw key_error(at, "expected \"M,DEG\", got \"" + *start + "\"");
          try {
            p.perturbation.start_position_m = parse_double("M", start->substr(0, comma));
            p.perturbation.start_heading_deg = parse_double("DEG", start->substr(comma + 1));
          } catch (const Error& e) {
            throw key_error(at, e.message());
          }
          p.flags = "--perturb-start " + *start;
        }
        std::optional<double> noise, keep;
        r.optional("point_noise", noise);
        r.optional("keep_points", keep);
        auto flag = [&](const char* name, const std::optional<double>& value) {
          if (value)
            p.flags += (p.flags.empty() ? "" : " ") + std::string(name) + " " +
                       nlohmann::json(*value).dump();
        };
        if (noise) p.perturbation.point_noise_sigma_m = *noise;
        if (keep) p.perturbation.keep_fraction = *keep;
        flag("--point-noise", noise);
        flag("--keep-points", keep);
        r.field_in("repeat", p.repeat, 1, 1000);
        r.finish();
        try {
          p.perturbation.validate();
        } catch (const Error& e) {
          throw key_error(path, e.message());
        }
        if (p.repeat > 1 && !p.perturbation.active())
          throw key_error(join_path(path, "repeat"),
                          "without a perturbation every repeat is the same run");
      });
}

}  // namespace

Sweep load_sweep(const std::string& file) {
  return parse_sweep(io::read_file(file, io::kMaxJsonBytes), file);
}

Sweep parse_sweep(const std::string& text, const std::string& file) {
  const nlohmann::json document = io::parse_json(text, file);
  try {
    io::detail::JsonReader r(document, "");
    const nlohmann::json& settings =
        r.require("settings", "the list of settings, [{\"label\": ..}, ...]");
    const nlohmann::json* perturbations = r.take("perturbations");
    r.finish();
    if (!settings.is_array() || settings.empty())
      throw key_error("settings", "expected an array with at least one setting, got " +
                                      io::short_dump(settings));
    Sweep sweep;
    sweep.settings = read_settings(settings);
    if (perturbations) {
      if (!perturbations->is_array() || perturbations->empty())
        throw key_error("perturbations",
                        "expected a non-empty array, got " + io::short_dump(*perturbations));
      sweep.perturbations = read_perturbations(*perturbations);
    }
    return sweep;
  } catch (const Error& e) {
    throw parkbench::io::file_error(file, e);
  }
}

std::string format_sweep_table(const std::vector<SweepRow>& rows) {
  std::string out =
      "| setting | success | time (ms) | distance (m) | pivots |\n"
      "|---|---:|---:|---:|---:|\n";
  for (const SweepRow& row : rows) {
    const score::Summary& s = row.summary;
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
