#pragma once
// An evaluation suite: one planner on several named sets of scenes in one run (a ParkBench
// folder, a folder of TPCAP cases, the bundled scenarios, sets generated on the fly from
// reserved test seeds), one table row and one JSON entry per set. The file format and the seed
// ranges are in docs/suite.md; the default suite is configs/suites/generalisation.json.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "parkbench/core/field_table.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/mpi/communicator.hpp"

namespace parkbench::eval {

//! Which reserved seed range (generator/scene_generator.hpp) a generated set's seed lies in.
enum class SeedRange { Train, Validation, Test };
inline constexpr config::Choice<SeedRange> kSeedRangeNames[] = {
    {"train", SeedRange::Train}, {"validation", SeedRange::Validation}, {"test", SeedRange::Test}};
const char* to_string(SeedRange range);  //!< its name in kSeedRangeNames
//! Throws parkbench::Error when `seed` lies outside every reserved range.
SeedRange seed_range(std::uint64_t seed);

//! One named set of a suite: either a folder of scenario files or a generated set.
struct SuiteSet {
  std::string name;  //!< row name in the table and the JSON, unique in the suite
  //! Folder of *.json (ParkBench) and/or *.csv (TPCAP) files; empty for a generated set. A
  //! relative path is resolved against the working directory, as --scenarios is.
  std::filesystem::path folder;
  //! Further folders tried in order when `folder` is absent ("folder": [A, B, ..] in the file).
  std::vector<std::filesystem::path> fallbacks{};
  //! An environment variable that, when set and not empty, names the folder instead (it must
  //! then exist): "env": "PARKBENCH_DATA".
  std::string env{};
  //! How to get data that is not shipped, for the one-line skip message: "get": "scripts/..".
  std::string get{};
  //! A missing folder skips the set with a warning instead of failing the suite (data that is
  //! not shipped, such as ParkBench and TPCAP).
  bool optional{false};
  bool generated{false};  //!< true: `generate` describes the set, `folder` is empty
  //! family, level, seed, n, check_solvable; threads are the run's.
  generator::SetRequest generate{};
  std::string about;  //!< one line for the docs, not used by the run
};

struct Suite {
  std::string name;            //!< "suite" key, else the file stem
  std::string source;          //!< the file it was read from (error messages)
  std::vector<SuiteSet> sets;  //!< in the order of the file
};

//! Parses a suite document; `source` names the file in errors ("FILE: config key
//! 'sets[2]/generate/seed': ..."). Throws parkbench::Error on unknown or missing keys, wrong
//! types, duplicate set names, a set with both or neither of "folder" and "generate", an
//! unknown family, n < 1 or a seed outside the reserved ranges.
Suite parse_suite(const nlohmann::json& document, const std::string& source);
//! Reads and parses a suite file.
Suite load_suite(const std::filesystem::path& file);

//! Finds a suite: `name_or_file` itself when it names an existing file, else NAME.json in each
//! of `search_dirs` in turn. Throws parkbench::Error listing the places looked in.
std::filesystem::path find_suite(const std::string& name_or_file,
                                 const std::vector<std::filesystem::path>& search_dirs);

//! A set's scenes, ready to plan.
struct LoadedSet {
  std::string name;
  std::string kind;                 //!< "folder" or "generated"
  std::string origin;               //!< the folder, or "family/level seed S (test seeds)"
  std::vector<Scenario> scenarios;  //!< empty when skipped
  bool skipped{false};              //!< optional folder that is absent
  std::string skip_reason;
  generator::SetResult generation{};  //!< generated sets: candidates, discards, times
};

//! Loads (or generates) every set. Generated sets use the generator's default config and
//! `threads` workers; the scenes do not depend on the thread count. Throws parkbench::Error
//! naming the suite file and the set on a missing required folder or a bad scene file.
std::vector<LoadedSet> load_suite_sets(const Suite& suite, int threads = 1);

struct SetReport {
  std::string name, kind, origin;
  bool skipped{false};
  std::string skip_reason;
  EvalReport report;  //!< empty when skipped
};

struct SuiteReport {
  std::string suite;    //!< Suite::name
  std::string planner;  //!< Planner::name()
  std::string label;    //!< method name (e.g. "rl (retry)"); empty: the planner's
  std::vector<SetReport> sets;
};

//! Called after each finished case: the set's name, cases done in this set and its size.
using SuiteCaseCallback = std::function<void(const std::string& set, std::size_t done,
                                             std::size_t total, const CaseResult& result)>;

//! Evaluates one planner on every loaded set with eval::evaluate() (the same protocol and
//! success check as a single-folder run). Skipped sets are carried over as skipped. With `comm`
//! of several ranks (collective) each set's cases are split over them (evaluate_on_ranks) and
//! every rank returns the whole report; `on_case` sees this rank's cases.
SuiteReport run_suite(const std::string& suite_name, const std::vector<LoadedSet>& sets,
                      const PlannerFactory& factory, const EvalOptions& options,
                      const SuiteCaseCallback& on_case = {},
                      const mpi::Communicator* comm = nullptr);

//! {"suite", "planner", ["label",] "sets": [{"name", "kind", "origin", "n", "successes",
//!  "success_rate", "mean_time_s", "mean_distance_m", "mean_pivots", "cases": [...]}],
//!  "skipped": [{"name", "reason"}]}; each set's keys and cases are report_to_json()'s.
std::string suite_report_to_json(const SuiteReport& report);
//! Written atomically; throws parkbench::Error naming the path.
void save_suite_report_json(const SuiteReport& report, const std::filesystem::path& file);
//! A Markdown table with a row per set (Set | Succ. (%) | Time (s) | Dist. (m) | Pivots, in
//! format_table()'s layout), skipped sets listed below it.
std::string format_suite_table(const SuiteReport& report);

}  // namespace parkbench::eval
