#include <spdlog/spdlog.h>

#include <iostream>
#include <utility>

#include "cli_common.hpp"
#include "eval_modes.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/suite.hpp"
#include "parkbench/trajectory/tracked_evaluation.hpp"

namespace parkbench::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

//! Where `--suite NAME` looks for NAME.json: the working directory's configs/suites, then the
//! source tree's and the install prefix's (both fixed at build time), then share/ next to the
//! executable (a relocated install).
std::vector<fs::path> suite_search_dirs() {
  std::vector<fs::path> dirs{fs::path("configs") / "suites", PARKBENCH_SOURCE_SUITE_DIR,
                             PARKBENCH_INSTALL_SUITE_DIR};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share" / "parkbench" / "suites");
  return dirs;
}

}  // namespace

int run_suite(const EvalRun& run, const std::string& suite_arg) {
  const CLI::App& app = run.app;
  const EvalFlags& flags = run.flags;
  const std::string& planner_name = run.planner;
  const json& config = run.config;
  const eval::EvalOptions& options = run.options;
  const mpi::Communicator& comm = run.comm;
  const RunFacts& facts = run.facts;
  for (const char* option :
       {"scenarios", "only", "spawn-stage", "spawns", "repeat", "csv", "svg-dir", "cl", "chunking"})
    if (app.count(std::string("--") + option) > 0)
      throw parkbench::Error(std::string("--suite: --") + option +
                             " does not apply to a suite (its sets come from the suite file)");
  const fs::path file = parkbench::eval::find_suite(suite_arg, suite_search_dirs());
  const parkbench::eval::Suite suite = parkbench::eval::load_suite(file);
  if (flags.json) {  // the suite file and its folders are inputs too
    std::vector<parkbench::cli::PathFlag> inputs{{"--suite", file.string()}};
    for (const auto& set : suite.sets)
      if (!set.generated)
        inputs.push_back({"--suite set '" + set.name + "'", set.folder.string(), true});
    parkbench::cli::check_outputs({{"--json", *flags.json}}, inputs);
  }
  spdlog::info("suite {} ({}): {} sets", suite.name, file.string(), suite.sets.size());
  const std::vector<parkbench::eval::LoadedSet> sets =
      parkbench::eval::load_suite_sets(suite, options.threads);
  std::size_t total = 0;
  for (const auto& s : sets) total += s.scenarios.size();
  spdlog::info("{}: {} cases in {} sets, {} thread(s), budget {} s", planner_name, total,
               sets.size(), options.threads, options.plan.time_budget_s);

  parkbench::cli::Progress progress(planner_name, total);
  std::size_t finished = 0, successes = 0;
  parkbench::eval::SuiteReport report = parkbench::eval::run_suite(
      suite.name, sets, [&] { return parkbench::make_planner(planner_name, config); }, options,
      [&](const std::string& set, std::size_t, std::size_t, const parkbench::eval::CaseResult& c) {
        if (c.metrics.success) ++successes;
        spdlog::debug("{}/{}: {} ({:.3f} s) {}", set, c.scenario,
                      parkbench::to_string(c.metrics.status), c.metrics.time_s, c.plan.message);
        ++finished;
        if (comm.is_root())  // rank 0's own cases: its share of the total
          progress.update(
              finished * static_cast<std::size_t>(comm.size()),
              set + ", success " + std::to_string(successes) + "/" + std::to_string(finished));
      },
      &comm);
  if (!comm.is_root()) return 0;  // rank 0 writes the one table and JSON
  std::size_t all_successes = 0;
  for (const auto& s : report.sets) all_successes += s.skipped ? 0 : s.report.summary.successes;
  progress.finish("success " + std::to_string(all_successes) + "/" + std::to_string(total));
  std::string label = flags.label.value_or(planner_name);
  if (!flags.label && flags.preset) label += " (" + *flags.preset + ")";
  report.label = label;
  // --track: each set's planned successes driven; --json gets each set's "track".
  std::vector<std::pair<std::string, parkbench::trajectory::TrackSummary>> track_rows;
  std::string track_failures;  // each set's, under its name
  json document = json::parse(parkbench::eval::suite_report_to_json(report));
  for (std::size_t i = 0; flags.track && i < report.sets.size() && i < sets.size(); ++i) {
    if (report.sets[i].skipped) continue;
    const auto tracked = track_cases(sets[i].scenarios, report.sets[i].report, options, flags,
                                     report.sets[i].name == "tpcap");
    track_rows.emplace_back(report.sets[i].name,
                            parkbench::trajectory::summarize_tracking(tracked));
    if (const std::string why = parkbench::trajectory::format_track_failures(tracked); !why.empty())
      track_failures += report.sets[i].name + ":\n" + why;
    for (json& set : document["sets"])
      if (set["name"] == report.sets[i].name)
        set["track"] =
            json::parse(parkbench::trajectory::tracking_to_json(track_rows.back().second, tracked));
  }
  std::cout << label << " on suite " << suite.name << ":\n\n"
            << parkbench::eval::format_suite_table(report);
  if (flags.track)
    std::cout << "\ntracked (the planned successes driven in closed loop):\n\n"
              << parkbench::trajectory::format_track_table(track_rows, "Set")
              << (track_failures.empty() ? "" : "\ntracked failures:\n" + track_failures);
  for (const auto& s : report.sets) {
    if (s.skipped || s.report.summary.successes == s.report.summary.n) continue;
    const std::size_t failed = s.report.summary.n - s.report.summary.successes;
    std::cout << "\n" << s.name << ": failed " << failed << ":";
    std::size_t shown = 0;  // the first few; --json has every case
    for (const auto& c : s.report.cases) {
      if (c.metrics.success) continue;
      if (++shown > 12) {
        std::cout << " ... (--json lists all)";
        break;
      }
      std::cout << ' ' << c.scenario << " (" << parkbench::to_string(c.metrics.status) << ")";
    }
  }
  std::cout << '\n' << std::flush;
  // The table is out before the file is written: a failed write loses nothing shown.
  if (flags.json) write_json_report(*flags.json, document, facts, options);
  return 0;
}

}  // namespace parkbench::cli
