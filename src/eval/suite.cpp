// Evaluation suites: parsing the suite file, loading or generating its sets, running one
// planner on all of them with eval::evaluate(), and the suite's JSON and table.
#include "parkbench/eval/suite.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <system_error>

#include "parkbench/core/error.hpp"
#include "parkbench/eval/rank_evaluation.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/field_json.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/scenario_io.hpp"

namespace parkbench::eval {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

using io::join_path;
using io::key_error;

//! The "generate" object of a set; `path` is where it sits in the suite file.
generator::SetRequest read_request(const json& j, const std::string& path) {
  io::detail::JsonReader r(j, path);
  generator::SetRequest request;
  std::string family;
  r.required("family", family, "rear_in, head_in, parallel or angled");
  try {
    request.family = generator::family_from_string(family);
  } catch (const Error& e) {
    throw key_error(join_path(path, "family"), e.message());
  }
  r.field("level", request.level);
  const std::string seed_key = join_path(path, "seed");
  const json& seed = r.require("seed", "a seed of a reserved range, docs/suite.md");
  if (!seed.is_number_unsigned())
    throw key_error(seed_key, "expected a non-negative integer, got " + io::short_dump(seed));
  request.seed = seed.get<std::uint64_t>();
  try {
    (void)seed_range(request.seed);
  } catch (const Error& e) {
    throw key_error(seed_key, e.message());
  }
  // A set is held whole while it is evaluated (about 36 KB a generated scene): 10,000 scenes keep
  // it near 400 MB. Larger sets: parkbench_generate streams them to disk, --scenarios reads them.
  r.required_in("n", request.n, 1, 10000, "scenes in the set");
  r.field("check_solvable", request.check_solvable);
  r.finish();
  return request;
}

SuiteSet read_set(const json& j, const std::string& path) {
  io::detail::JsonReader r(j, path);
  SuiteSet set;
  r.required("name", set.name, "the set's name");
  if (set.name.empty()) throw key_error(join_path(path, "name"), "empty");
  r.field("about", set.about);
  // "folder": a path, or a list of paths tried in order.
  std::vector<std::string> folders;
  if (const json* f = r.take("folder")) {
    const std::string key = join_path(path, "folder");
    const bool list = f->is_array() && !f->empty();
    if (!f->is_string() && !list)
      throw key_error(key, "expected a string (a folder) or a non-empty list of folders, got " +
                               io::short_dump(*f));
    for (const json& one : list ? *f : json::array({*f})) {
      if (!one.is_string() || one.get<std::string>().empty())
        throw key_error(key, "expected a folder path, got " + io::short_dump(one));
      folders.push_back(one.get<std::string>());
    }
  }
  const std::string folder = folders.empty() ? std::string() : folders.front();
  r.field("env", set.env);
  r.field("get", set.get);
  r.field("optional", set.optional);
  const json* generate = r.take("generate");
  r.finish();
  if (generate && (!set.env.empty() || !set.get.empty()))
    throw key_error(join_path(path, set.env.empty() ? "get" : "env"),
                    "only a folder set has \"env\" and \"get\"");
  if (folder.empty() == (generate == nullptr))
    throw key_error(join_path(path, "folder"),
                    "a set has either \"folder\" (a folder of scenario files) or "
                    "\"generate\" (a generated set), not both nor neither");
  if (generate) {
    if (set.optional)
      throw key_error(join_path(path, "optional"), "only a folder set can be optional");
    set.generated = true;
    set.generate = read_request(*generate, join_path(path, "generate"));
  } else {
    set.folder = folder;
    set.fallbacks.assign(folders.begin() + 1, folders.end());
  }
  return set;
}

//! A folder set's folder: $env when set (it must exist), else the first of folder and fallbacks
//! that exists, else `folder` (absent: the caller skips or fails).
fs::path set_folder(const SuiteSet& set, const std::string& where) {
  std::error_code ec;
  if (!set.env.empty())
    if (const char* value = std::getenv(set.env.c_str()); value && *value) {
      if (!fs::is_directory(value, ec))
        throw Error(where + ": $" + set.env + " '" + value + "': no such folder");
      return value;
    }
  if (fs::is_directory(set.folder, ec)) return set.folder;
  for (const fs::path& f : set.fallbacks)
    if (fs::is_directory(f, ec)) return f;
  return set.folder;
}

std::string describe(const generator::GeneratorConfig& config, const generator::SetRequest& r) {
  return std::string(generator::to_string(r.family)) + "/" + config.level_name(r.family, r.level) +
         " seed " + std::to_string(r.seed) + " (" + to_string(seed_range(r.seed)) + " seeds)";
}

}  // namespace

const char* to_string(SeedRange range) { return config::name_of(range, kSeedRangeNames); }

SeedRange seed_range(std::uint64_t seed) {
  if (seed >= parkbench::kTestSeedBegin && seed < parkbench::kSeedEnd) return SeedRange::Test;
  if (seed >= parkbench::kValidationSeedBegin && seed < parkbench::kTestSeedBegin)
    return SeedRange::Validation;
  if (seed < parkbench::kValidationSeedBegin) return SeedRange::Train;  // kTrainSeedBegin is 0
  throw Error("seed " + std::to_string(seed) + " lies outside the reserved ranges (train [" +
              std::to_string(parkbench::kTrainSeedBegin) + ", " +
              std::to_string(parkbench::kValidationSeedBegin) + "), validation [" +
              std::to_string(parkbench::kValidationSeedBegin) + ", " +
              std::to_string(parkbench::kTestSeedBegin) + "), test [" +
              std::to_string(parkbench::kTestSeedBegin) + ", " +
              std::to_string(parkbench::kSeedEnd) + "))");
}

Suite parse_suite(const json& document, const std::string& source) {
  try {
    if (!document.is_object())
      throw Error("suite: expected a JSON object, got " + io::short_dump(document));
    io::detail::JsonReader r(document, "");
    Suite suite;
    suite.source = source;
    r.field("suite", suite.name);
    std::string description;
    r.field("description", description);
    const json& sets = r.require("sets", "the list of sets");
    r.finish();
    if (suite.name.empty()) suite.name = fs::path(source).stem().string();
    if (!sets.is_array() || sets.empty())
      throw key_error("sets", "expected a non-empty array of sets, got " + io::short_dump(sets));
    std::set<std::string> names;
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const std::string path = join_path("sets", std::to_string(i));
      suite.sets.push_back(read_set(sets[i], path));
      if (!names.insert(suite.sets.back().name).second)
        throw key_error(join_path(path, "name"), "'" + suite.sets.back().name + "' names two sets");
    }
    return suite;
  } catch (const Error& e) {
    throw parkbench::io::file_error(source, e);
  }
}

Suite load_suite(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw Error(file.string() + ": no such suite file");
  return parse_suite(parkbench::io::read_config_json(file), file.string());
}

fs::path find_suite(const std::string& name_or_file, const std::vector<fs::path>& search_dirs) {
  if (name_or_file.empty()) throw Error("--suite: empty suite name");
  std::error_code ec;
  if (fs::is_regular_file(name_or_file, ec)) return name_or_file;
  const bool plain_name = fs::path(name_or_file).filename() == name_or_file &&
                          fs::path(name_or_file).extension() != ".json";
  std::string looked = name_or_file;
  if (plain_name) {
    for (const fs::path& dir : search_dirs) {
      const fs::path candidate = dir / (name_or_file + ".json");
      if (fs::is_regular_file(candidate, ec)) return candidate;
      looked += ", " + candidate.string();
    }
  }
  // The suites there are, for a misspelt name (the shipped one is spelt "generalisation").
  std::set<std::string> known;
  for (const fs::path& dir : search_dirs)
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.path().extension() == ".json") known.insert(entry.path().stem().string());
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  throw Error("suite '" + name_or_file + "' not found (looked for " + looked + ")" +
              (list.empty() ? std::string() : "; known suites: " + list));
}

std::vector<LoadedSet> load_suite_sets(const Suite& suite, int threads) {
  std::vector<LoadedSet> out;
  std::optional<generator::GeneratorConfig> config;  // built only when a set is generated
  for (std::size_t i = 0; i < suite.sets.size(); ++i) {
    const SuiteSet& set = suite.sets[i];
    const std::string where =
        suite.source + ": sets/" + std::to_string(i) + " ('" + set.name + "')";
    LoadedSet loaded;
    loaded.name = set.name;
    if (set.generated) {
      if (!config) config = generator::default_generator_config();
      generator::SetRequest request = set.generate;
      request.threads = threads;
      loaded.kind = "generated";
      try {
        loaded.origin = describe(*config, request);
        loaded.generation = generator::generate_set_with_progress(*config, request, set.name);
      } catch (const Error& e) {
        throw Error(where + ": " + e.message());
      }
      loaded.scenarios = loaded.generation.scenes;
      spdlog::info(
          "{}: {} scenes of {} generated in {:.1f} s (+{:.1f} s solvability check, "
          "{} of {} candidates discarded)",
          set.name, loaded.scenarios.size(), loaded.origin, loaded.generation.generate_s,
          loaded.generation.check_s, loaded.generation.discarded, loaded.generation.candidates);
    } else {
      loaded.kind = "folder";
      const fs::path folder = set_folder(set, where);
      loaded.origin = folder.string();
      if (!fs::is_directory(folder)) {
        std::string tried = set.folder.string();
        for (const fs::path& f : set.fallbacks) tried += ", " + f.string();
        std::string reason =
            "folder " + tried + " not found (relative paths are taken from the working directory)";
        if (!set.get.empty())
          reason += "; get it with " + set.get + (set.env.empty() ? "" : " or set $" + set.env);
        if (!set.optional) throw Error(where + ": " + reason);
        spdlog::warn("{}: skipped, {}", set.name, reason);
        loaded.skipped = true;
        loaded.skip_reason = reason;
      } else {
        try {
          loaded.scenarios = load_scenario_dir(folder);
        } catch (const Error& e) {
          throw Error(where + ": " + e.message());
        }
      }
    }
    out.push_back(std::move(loaded));
  }
  return out;
}

SuiteReport run_suite(const std::string& suite_name, const std::vector<LoadedSet>& sets,
                      const PlannerFactory& factory, const EvalOptions& options,
                      const SuiteCaseCallback& on_case, const mpi::Communicator* comm) {
  const mpi::SingleProcess single;
  SuiteReport report;
  report.suite = suite_name;
  for (const LoadedSet& set : sets) {
    SetReport r;
    r.name = set.name;
    r.kind = set.kind;
    r.origin = set.origin;
    r.skipped = set.skipped;
    r.skip_reason = set.skip_reason;
    if (!set.skipped) {
      r.report = evaluate_on_ranks(comm ? *comm : single, set.scenarios, factory, options,
                                   [&](std::size_t done, std::size_t total, const CaseResult& c) {
                                     if (on_case) on_case(set.name, done, total, c);
                                   });
      report.planner = r.report.planner;
    }
    report.sets.push_back(std::move(r));
  }
  if (report.planner.empty() && factory) report.planner = factory()->name();
  return report;
}

std::string suite_report_to_json(const SuiteReport& report) {
  json sets = json::array(), skipped = json::array();
  for (const SetReport& s : report.sets) {
    if (s.skipped) {
      skipped.push_back({{"name", s.name}, {"origin", s.origin}, {"reason", s.skip_reason}});
      continue;
    }
    // The set's summary and cases exactly as a single-folder run writes them.
    json one = json::parse(report_to_json(s.report));
    json entry{{"name", s.name}, {"kind", s.kind}, {"origin", s.origin}};
    for (const char* key : {"n", "successes", "success_rate", "mean_time_s", "mean_distance_m",
                            "mean_pivots", "median_time_s", "p90_time_s", "max_time_s", "cases"})
      entry[key] = std::move(one[key]);
    sets.push_back(std::move(entry));
  }
  json j{{"suite", report.suite},
         {"planner", report.planner},
         {"sets", std::move(sets)},
         {"skipped", std::move(skipped)}};
  if (!report.label.empty()) j["label"] = report.label;
  return j.dump(2) + "\n";
}

void save_suite_report_json(const SuiteReport& report, const fs::path& file) {
  io::write_file_atomically(file, suite_report_to_json(report));
}

std::string format_suite_table(const SuiteReport& report) {
  std::vector<TableRow> rows;
  std::string skipped;
  for (const SetReport& s : report.sets) {
    if (s.skipped) {
      skipped += "  " + s.name + ": skipped, " + s.skip_reason + "\n";
      continue;
    }
    rows.push_back(
        {s.name + " (n = " + std::to_string(s.report.summary.n) + ")", s.report.summary});
  }
  std::string out = format_table(rows, "Set");
  if (!skipped.empty()) out += "\n" + skipped;
  return out;
}

}  // namespace parkbench::eval
