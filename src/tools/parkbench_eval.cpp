// parkbench_eval: runs a planner on every scenario of a folder and prints the paper's table
// (Method | Succ. (%) | Time (s) | Dist. (m) | Pivots), optionally writing JSON, CSV and SVGs.
// Under mpirun the ranks split the cases and rank 0 writes the one table and JSON, identical to
// one process except for the measured times (docs/cluster.md).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "eval_compare.hpp"
#include "eval_flags.hpp"
#include "eval_sweep.hpp"
#include "eval_watch.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/rank_evaluation.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/eval/suite.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/io/path_io.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/mpi/job.hpp"
#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/render/svg_renderer.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/trajectory/tracked_evaluation.hpp"
#include "parkbench/trajectory/trajectory_config_json.hpp"
#include "parkbench/trajectory/trajectory_plots.hpp"
#include "provenance.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep))
    if (!part.empty()) parts.push_back(part);
  return parts;
}

//! Applies "--set a=1,b/c=true" (cli::apply_settings); `what` names where the text came from in
//! errors ("option --set", or a sweep file's setting).
void apply_overrides(json& config, const std::string& text, const std::string& what) {
  parkbench::cli::apply_settings(config, text, what);
}

struct Columns {
  std::string cl, chunking;
};

//! The table's CL and Chunking entries for a policy: from the chunking it was trained with and
//! its training config's start stage (a run that starts at the last stage has no curriculum).
Columns policy_columns(const std::string& file) {
  const parkbench::rl::Checkpoint c = parkbench::rl::load_checkpoint(file);
  Columns out;
  out.chunking =
      c.chunking.horizon <= 1
          ? "✗"
          : "✓ (h = " + std::to_string(c.chunking.horizon) + ", " +
                (c.chunking.mode == parkbench::ChunkMode::Repeat ? "repeat" : "sequence") + ")";
  parkbench::io::check_json_limits(c.config_json, file + ": the training config it embeds");
  const json config = json::parse(c.config_json, nullptr, /*allow_exceptions=*/false);
  int start_stage = 1, stages = 8;
  if (config.is_object()) {
    if (config.contains("start_stage") && config["start_stage"].is_number_integer())
      start_stage = config["start_stage"].get<int>();
    if (config.contains("curriculum") && config["curriculum"].contains("stages") &&
        config["curriculum"]["stages"].is_array())
      stages = static_cast<int>(config["curriculum"]["stages"].size());
  }
  out.cl = start_stage < stages ? "✓" : "✗";
  return out;
}

//! --track's settings: --track-config FILE's (or the defaults), with TPCAP's motion limits for
//! TPCAP cases unless the file sets "limits".
parkbench::trajectory::TrackingOptions tracking_options(const parkbench::cli::EvalFlags& flags,
                                                        bool tpcap_case) {
  parkbench::trajectory::TrackingOptions track;
  json file = json::object();
  if (flags.track_config) file = parkbench::io::read_config_json(*flags.track_config);
  try {
    track = file.get<parkbench::trajectory::TrackingOptions>();
  } catch (const parkbench::Error& e) {
    throw parkbench::Error("--track-config " + flags.track_config.value_or("") + ": " +
                           e.message());
  }
  if (tpcap_case && !(file.is_object() && file.contains("limits")))
    track.limits = parkbench::trajectory::MotionLimits::tpcap();
  return track;
}

//! --track: every planned success of `report` driven (trajectory/tracked_evaluation.hpp), each
//! from the start it was planned from.
std::vector<parkbench::trajectory::TrackedCase> track_cases(
    std::vector<parkbench::Scenario> scenes, const parkbench::eval::EvalReport& report,
    const parkbench::eval::EvalOptions& options, const parkbench::cli::EvalFlags& flags,
    bool tpcap_case) {
  for (std::size_t k = 0; k < scenes.size() && k < report.cases.size(); ++k)
    scenes[k].start = report.cases[k].start;
  const parkbench::trajectory::TrackingOptions track = tracking_options(flags, tpcap_case);
  return parkbench::trajectory::track_report(scenes, report, options.criteria, track,
                                             options.threads);
}

//! A --json report, stamped with how it was made (provenance.hpp), written atomically; an error
//! names --json.
void write_json(const std::string& file, json document, const parkbench::cli::RunFacts& facts,
                const parkbench::eval::EvalOptions& options) {
  parkbench::cli::stamp(document, facts, options);
  parkbench::cli::write_output({"--json", file}, [&] {
    parkbench::io::write_file_atomically(file, document.dump(2) + "\n");
  });
}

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

//! parkbench_eval --suite: one planner on every set of the suite, a table row per set.
int run_suite(const CLI::App& app, const parkbench::cli::EvalFlags& flags,
              const std::string& suite_arg, const std::string& planner_name, const json& config,
              const parkbench::eval::EvalOptions& options, const parkbench::mpi::Communicator& comm,
              const parkbench::cli::RunFacts& facts) {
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
  if (flags.json) write_json(*flags.json, document, facts, options);
  return 0;
}

//! One planner config on every scenario under `repeats` seeds (first_seed, first_seed + 1, ...),
//! the cases pooled into one report; rank 0 shows the progress.
struct Pooled {
  parkbench::eval::EvalReport report;
  std::vector<std::size_t> case_scenario;  //!< report.cases[k] is scenarios[case_scenario[k]]
};
Pooled evaluate_repeats(const parkbench::mpi::Communicator& comm,
                        const std::vector<parkbench::Scenario>& scenarios,
                        const std::string& planner_name, const json& config,
                        parkbench::eval::EvalOptions options, long repeats,
                        std::uint64_t first_seed, const std::string& progress_label) {
  const std::size_t total = scenarios.size() * static_cast<std::size_t>(repeats);
  parkbench::cli::Progress progress(progress_label, total);
  std::size_t successes = 0, finished = 0;
  Pooled out;
  parkbench::eval::EvalReport& report = out.report;
  std::vector<parkbench::score::CaseMetrics> pooled;
  for (std::int64_t r = 0; r < repeats; ++r) {
    options.perturbation.seed = first_seed + static_cast<std::uint64_t>(r);
    options.plan.seed = options.perturbation.seed;
    const parkbench::eval::EvalReport one = parkbench::eval::evaluate_on_ranks(
        comm, scenarios, [&] { return parkbench::make_planner(planner_name, config); }, options,
        [&](std::size_t, std::size_t, const parkbench::eval::CaseResult& c) {
          if (c.metrics.success) ++successes;
          spdlog::debug("{}: {} ({:.3f} s) {}", c.scenario, parkbench::to_string(c.metrics.status),
                        c.metrics.time_s, c.plan.message);
          ++finished;
          if (comm.is_root())  // rank 0's own cases: its share of the total
            progress.update(
                finished * static_cast<std::size_t>(comm.size()),
                "success " + std::to_string(successes) + "/" + std::to_string(finished));
        });
    if (options.perturbation.active())
      spdlog::info("seed {}: success {}/{}", options.perturbation.seed, one.summary.successes,
                   one.summary.n);
    report.planner = one.planner;
    for (std::size_t i = 0; i < one.cases.size(); ++i) {
      report.cases.push_back(one.cases[i]);
      pooled.push_back(one.cases[i].metrics);
      out.case_scenario.push_back(i);
    }
  }
  report.summary = parkbench::score::summarize(pooled);
  if (comm.is_root())
    progress.finish("success " + std::to_string(report.summary.successes) + "/" +
                    std::to_string(total));
  return out;
}

//! `count` cases of stage `stage` of the rollout curriculum (no replay of earlier stages), each
//! on a scenario drawn uniformly; the same cases for the same seed, named "SCENARIO#k".
std::vector<parkbench::Scenario> spawn_starts(const std::vector<parkbench::Scenario>& scenarios,
                                              int stage, long count, std::uint64_t seed) {
  if (scenarios.empty()) throw parkbench::Error("--spawn-stage: no scenarios");
  parkbench::CurriculumConfig no_replay;
  no_replay.replay_fraction = 0.0;
  const parkbench::StartSampler sampler = parkbench::make_start_sampler(no_replay, stage);
  const parkbench::WorldSet worlds = parkbench::make_worlds(scenarios, parkbench::EnvConfig{});
  parkbench::Rng rng(seed);
  std::vector<parkbench::Scenario> spawned;
  for (long k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(rng.below(scenarios.size()));
    parkbench::Scenario s = scenarios[i];
    s.start = sampler(*worlds[i], static_cast<int>(i), rng).pose;
    s.name += "#" + std::to_string(k);
    spawned.push_back(std::move(s));
  }
  return spawned;
}

//! parkbench_eval --sweep FILE: the folder's cases under each setting of FILE (eval_sweep.hpp),
//! a Markdown row per setting, or with the file's perturbations a row per perturbation and a
//! column per setting; --json FILE gets every run's report. A setting with a spawn stage runs on
//! the cases --spawn-stage would give (spawned once per stage).
int run_sweep(const parkbench::cli::EvalFlags& flags, const std::string& file,
              const std::vector<parkbench::Scenario>& scenarios, const std::string& planner_name,
              const json& base_config, const parkbench::eval::EvalOptions& options, long repeats,
              std::uint64_t first_seed, const parkbench::mpi::Communicator& comm,
              const parkbench::cli::RunFacts& facts) {
  for (const auto& [given, option] : {std::pair{flags.csv.has_value(), "--csv"},
                                      {flags.svg_dir.has_value(), "--svg-dir"},
                                      {flags.label.has_value(), "--label"},
                                      {flags.cl.has_value(), "--cl"},
                                      {flags.chunking.has_value(), "--chunking"}})
    if (given)
      throw parkbench::Error(std::string("--sweep: ") + option +
                             " does not apply to a sweep (a row per setting, labelled by it)");
  const parkbench::cli::Sweep sweep = parkbench::cli::load_sweep(file);
  const std::vector<parkbench::cli::SweepSetting>& settings = sweep.settings;
  std::vector<json> configs;
  for (const parkbench::cli::SweepSetting& setting : settings) {
    json config = base_config;
    if (setting.preset) config["preset"] = *setting.preset;
    if (setting.set)
      apply_overrides(config, *setting.set,
                      file + ": settings[" + std::to_string(configs.size()) + "].set (setting '" +
                          setting.label + "')");
    try {  // every setting's config is checked before the first runs
      (void)parkbench::make_planner(planner_name, config);
    } catch (const parkbench::Error& e) {
      throw parkbench::Error(file + ": setting '" + setting.label + "': " + e.message());
    }
    configs.push_back(std::move(config));
  }
  std::map<int, std::vector<parkbench::Scenario>> spawned;  // stage -> its cases
  for (const parkbench::cli::SweepSetting& setting : settings)
    if (setting.spawn_stage && !spawned.count(*setting.spawn_stage)) {
      if (flags.spawn_stage)
        throw parkbench::Error("--sweep: --spawn-stage does not apply: setting '" + setting.label +
                               "' of " + file + " has its own spawn_stage");
      spawned[*setting.spawn_stage] =
          spawn_starts(scenarios, *setting.spawn_stage,
                       flags.spawns.value_or(parkbench::cli::kDefaultSpawns), first_seed);
    }
  auto cases_of =
      [&](const parkbench::cli::SweepSetting& setting) -> const std::vector<parkbench::Scenario>& {
    return setting.spawn_stage ? spawned.at(*setting.spawn_stage) : scenarios;
  };
  // A setting's --json report, with the stage its cases were spawned as (absent: logged starts)
  // and the provenance of its own planner config and perturbation.
  auto setting_report = [&](const Pooled& pooled, const parkbench::cli::SweepSetting& setting,
                            const json& config, const parkbench::eval::EvalOptions& run_options) {
    json report = json::parse(parkbench::eval::report_to_json(pooled.report));
    if (setting.spawn_stage) report["spawn_stage"] = *setting.spawn_stage;
    parkbench::cli::RunFacts run = facts;
    run.config = config;
    if (setting.preset) run.preset = *setting.preset;
    report["provenance"] = parkbench::cli::provenance(run, run_options);
    return report;
  };
  if (!sweep.perturbations.empty())
    for (const auto& [given, option] :
         {std::pair{flags.perturb_start.has_value(), "--perturb-start"},
          {flags.point_noise.has_value(), "--point-noise"},
          {flags.keep_points.has_value(), "--keep-points"},
          {flags.repeat.has_value(), "--repeat"}})
      if (given)
        throw parkbench::Error(std::string("--sweep: ") + option + " does not apply: " + file +
                               " has perturbations (a row each)");
  spdlog::info("sweep {}: {} settings of {} on {} scenarios", file, settings.size(), planner_name,
               scenarios.size());
  if (!sweep.perturbations.empty()) {
    std::vector<std::vector<parkbench::cli::SweepCell>> cells;
    json reports = json::array();
    for (const parkbench::cli::SweepPerturbation& p : sweep.perturbations) {
      parkbench::eval::EvalOptions perturbed = options;
      perturbed.perturbation = p.perturbation;
      cells.emplace_back();
      for (std::size_t i = 0; i < settings.size(); ++i) {
        const std::vector<parkbench::Scenario>& setting_cases = cases_of(settings[i]);
        Pooled pooled = evaluate_repeats(comm, setting_cases, planner_name, configs[i], perturbed,
                                         p.repeat, first_seed, p.label + " / " + settings[i].label);
        if (!comm.is_root()) continue;
        parkbench::cli::SweepCell cell;
        cell.cases_per_seed = setting_cases.size();
        const auto& cases = pooled.report.cases;  // seed after seed, scenarios in order
        for (std::size_t k = 0; k < cases.size(); ++k) {
          if (k % setting_cases.size() == 0) cell.successes.push_back(0);
          cell.successes.back() += cases[k].metrics.success ? 1 : 0;
        }
        cells.back().push_back(std::move(cell));
        pooled.report.label = settings[i].label;
        if (flags.json) {
          json one = setting_report(pooled, settings[i], configs[i], perturbed);
          one["perturbation"] = p.label;
          reports.push_back(std::move(one));
        }
      }
    }
    if (!comm.is_root()) return 0;
    std::cout << parkbench::cli::format_sweep_grid(sweep, cells) << std::flush;
    if (flags.json)
      write_json(*flags.json, json{{"sweep", file}, {"planner", planner_name}, {"runs", reports}},
                 facts, options);
    return 0;
  }
  std::vector<parkbench::cli::SweepRow> rows;
  json reports = json::array();
  for (std::size_t i = 0; i < settings.size(); ++i) {
    Pooled pooled = evaluate_repeats(comm, cases_of(settings[i]), planner_name, configs[i], options,
                                     repeats, first_seed, settings[i].label);
    if (!comm.is_root()) continue;
    pooled.report.label = settings[i].label;
    rows.push_back({settings[i].label, pooled.report.summary});
    if (flags.json) reports.push_back(setting_report(pooled, settings[i], configs[i], options));
  }
  if (!comm.is_root()) return 0;
  std::cout << parkbench::cli::format_sweep_table(rows) << std::flush;
  if (flags.json)
    write_json(*flags.json, json{{"sweep", file}, {"planner", planner_name}, {"settings", reports}},
               facts, options);
  return 0;
}

//! The report files against every file the evaluation reads: the scenarios (or the suite's
//! sets, checked in run_suite), --config, the policy, --sweep.
void check_eval_outputs(const parkbench::cli::EvalFlags& flags, const json& config,
                        const fs::path& dir) {
  using parkbench::cli::PathFlag;
  std::vector<PathFlag> outputs, inputs;
  if (flags.json) outputs.push_back({"--json", *flags.json});
  if (flags.csv) outputs.push_back({"--csv", *flags.csv});
  if (flags.svg_dir) outputs.push_back({"--svg-dir", *flags.svg_dir, true});
  if (!flags.suite)
    inputs.push_back(
        {flags.scenarios ? "--scenarios" : "--scenarios (default)", dir.string(), true});
  if (flags.config) inputs.push_back({"--config", *flags.config});
  if (const auto policy = config.find("policy"); policy != config.end() && policy->is_string())
    inputs.push_back({flags.policy ? "--policy" : "the planner config's \"policy\"",
                      policy->get<std::string>()});
  if (flags.sweep) inputs.push_back({"--sweep", *flags.sweep});
  parkbench::cli::check_outputs(outputs, inputs);
  // Still before any work: the folders made and each output's place writable.
  parkbench::cli::prepare_outputs(outputs);
}

//! --watch RUN_DIR: the rl planner on the folder, one process; no report files (the CSV in
//! RUN_DIR is its output).
void check_watch_flags(const CLI::App& app, const parkbench::cli::EvalFlags& flags,
                       const parkbench::mpi::Communicator& comm) {
  if (comm.size() > 1)
    throw parkbench::mpi::CollectiveError("--watch runs in one process; start it without mpirun");
  if (app.count("--planner") && flags.planner != "rl")
    throw parkbench::Error("--watch: scores a training run's checkpoints: --planner rl only");
  for (const char* option : {"--policy", "--suite", "--sweep", "--json", "--csv", "--svg-dir",
                             "--label", "--cl", "--chunking"})
    if (app.count(option))
      throw parkbench::Error(std::string("--watch: ") + option +
                             " does not apply (RUN_DIR/logged_starts.csv gets a row per "
                             "checkpoint)");
}

//! The scenarios of --only (file stems), in the folder's order; throws naming those missing.
std::vector<parkbench::Scenario> only_scenarios(std::vector<parkbench::Scenario> scenarios,
                                                const std::string& only, const fs::path& dir) {
  const std::vector<std::string> names = split(only, ',');
  const std::set<std::string> wanted(names.begin(), names.end());
  std::vector<parkbench::Scenario> kept;
  std::set<std::string> missing = wanted;
  for (auto& s : scenarios) {
    missing.erase(s.name);
    if (wanted.count(s.name)) kept.push_back(std::move(s));
  }
  if (!missing.empty()) {
    std::string list;
    for (const std::string& name : missing) list += (list.empty() ? "" : ", ") + name;
    const fs::path first(*missing.begin());
    throw parkbench::Error("--only: not scenarios of " + dir.string() + ": " + list +
                           (first.has_extension()
                                ? " (names are file stems, e.g. " + first.stem().string() + ")"
                                : std::string()));
  }
  return kept;
}

//! --paths-dir DIR: each case's planned path as DIR/CASE.json (io::save_path's format, which
//! parkbench_render --path reads); an error names --paths-dir.
void write_paths(const std::string& dir, const parkbench::eval::EvalReport& report) {
  parkbench::cli::write_output({"--paths-dir", dir, true}, [&] {
    fs::create_directories(dir);  // a planner's folder under it (--planner a,b,c)
    for (const auto& c : report.cases)
      parkbench::io::save_path(c.plan.path, fs::path(dir) / (c.scenario + ".json"));
  });
}

//! parkbench_eval --planner a,b,c: each planner with its defaults on the same cases, one table
//! (a row per planner), --json with every planner's report and provenance, --budget-plot.
int compare_planners(const CLI::App& app, const parkbench::cli::EvalFlags& flags,
                     const parkbench::cli::CompareFlags& compare,
                     const parkbench::mpi::Communicator& comm, int argc, char** argv) {
  using parkbench::cli::PathFlag;
  const std::vector<std::string> planners = parkbench::cli::planner_list(flags.planner);
  for (const char* option :
       {"config", "preset", "set", "suite", "sweep", "watch", "track", "track-config", "label",
        "cl", "chunking", "csv", "svg-dir", "repeat", "spawn-stage", "spawns", "perturb-start",
        "point-noise", "keep-points"})
    if (const CLI::Option* o = app.get_option_no_throw(std::string("--") + option);
        o && o->count() > 0)
      throw parkbench::Error("--planner " + flags.planner + ": --" + option +
                             " applies to one planner (several planners run with their "
                             "defaults; run one planner per call for other settings)");
  const fs::path dir = parkbench::cli::scenario_folder(flags.scenarios);
  std::vector<PathFlag> outputs;
  if (flags.json) outputs.push_back({"--json", *flags.json});
  if (compare.budget_plot) outputs.push_back({"--budget-plot", *compare.budget_plot});
  if (compare.paths_dir) outputs.push_back({"--paths-dir", *compare.paths_dir, true});
  std::vector<PathFlag> inputs{
      {flags.scenarios ? "--scenarios" : "--scenarios (default)", dir.string(), true}};
  if (flags.policy) inputs.push_back({"--policy", *flags.policy});
  parkbench::cli::check_outputs(outputs, inputs);
  parkbench::cli::prepare_outputs(outputs);

  parkbench::eval::EvalOptions options;
  options.threads = flags.threads.value_or(1);
  options.plan.time_budget_s = flags.time_budget.value_or(options.plan.time_budget_s);
  if (flags.vehicle) {
    try {
      options.criteria.vehicle = parkbench::VehicleParams::preset(*flags.vehicle);
    } catch (const parkbench::Error& e) {
      throw parkbench::Error("--vehicle: " + e.message());
    }
  }
  const std::uint64_t first_seed = flags.seed.value_or(1);
  options.plan.seed = first_seed;
  options.validate();
  std::vector<json> configs;
  for (const std::string& name : planners) {
    json config = json::object();
    const bool policy_planner = name == "rl" || name == "rl_search";
    try {
      if (policy_planner)
        config["policy"] = flags.policy ? *flags.policy : parkbench::cli::find_shipped_policy();
      if (flags.vehicle && policy_planner)
        throw parkbench::Error("--vehicle: the " + name +
                               " planner drives the car its policy was trained with");
      if (flags.vehicle)
        (name == "primitive_astar" ? config["env"] : config)["vehicle"]["preset"] = *flags.vehicle;
      (void)parkbench::make_planner(name, config);
    } catch (const parkbench::Error& e) {
      throw parkbench::Error("--planner " + name + ": " + e.message());
    }
    configs.push_back(std::move(config));
  }
  std::vector<parkbench::Scenario> scenarios = parkbench::load_scenario_dir(dir);
  if (flags.only) scenarios = only_scenarios(std::move(scenarios), *flags.only, dir);
  spdlog::info("{} planners on {} scenarios from {}, {} thread(s), budget {} s", planners.size(),
               scenarios.size(), dir.string(), options.threads, options.plan.time_budget_s);

  std::vector<parkbench::cli::Compared> runs;
  std::vector<parkbench::eval::TableRow> rows;
  json reports = json::array();
  for (std::size_t i = 0; i < planners.size(); ++i) {
    Pooled pooled = evaluate_repeats(comm, scenarios, planners[i], configs[i], options, 1,
                                     first_seed, planners[i]);
    if (!comm.is_root()) continue;
    parkbench::eval::EvalReport& report = pooled.report;
    report.label = planners[i];
    report.cl = report.chunking = "✗";
    if (const auto policy = configs[i].find("policy"); policy != configs[i].end()) {
      const Columns c = policy_columns(policy->get<std::string>());
      report.cl = c.cl;
      report.chunking = c.chunking;
    }
    rows.push_back({report.label, report.summary, report.cl, report.chunking});
    parkbench::cli::RunFacts facts;
    facts.planner = planners[i];
    facts.config = configs[i];
    facts.seed = first_seed;
    facts.argv.assign(argv, argv + argc);
    json one = json::parse(parkbench::eval::report_to_json(report));
    one["provenance"] = parkbench::cli::provenance(facts, options);
    reports.push_back(std::move(one));
    runs.push_back({planners[i], std::move(report)});
  }
  if (!comm.is_root()) return 0;
  std::cout << parkbench::eval::format_table(rows);
  for (const auto& run : runs)
    std::cout << "\n"
              << run.planner << ": failed " << run.report.summary.n - run.report.summary.successes
              << " of " << run.report.summary.n;
  std::cout << '\n' << std::flush;
  // The table is out before the files are written.
  if (flags.json) {
    parkbench::cli::RunFacts facts;
    facts.planner = flags.planner;
    facts.seed = first_seed;
    facts.argv.assign(argv, argv + argc);
    write_json(*flags.json, json{{"planners", planners}, {"runs", std::move(reports)}}, facts,
               options);
  }
  if (compare.budget_plot)
    parkbench::cli::write_output({"--budget-plot", *compare.budget_plot}, [&] {
      parkbench::io::write_file_atomically(
          *compare.budget_plot,
          parkbench::cli::success_by_time_svg(
              runs, options.plan.time_budget_s,
              "cases solved within the budget, " + std::to_string(scenarios.size()) + " cases"));
    });
  if (compare.paths_dir)
    for (const auto& run : runs)
      write_paths((fs::path(*compare.paths_dir) / run.planner).string(), run.report);
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app;
  parkbench::cli::init_app(app, parkbench::cli::kEvalUsage);
  parkbench::cli::EvalFlags flags;
  parkbench::cli::declare_eval_flags(app, flags);
  parkbench::cli::CompareFlags compare;
  parkbench::cli::declare_compare_flags(app, compare);
  if (!parkbench::cli::parse(app, argc, argv)) return 0;
  const parkbench::mpi::Communicator& comm = parkbench::mpi::job();
  // Every rank must run the same evaluation.
  parkbench::mpi::require_same_run(comm, parkbench::cli::command_line_text(argc, argv));
  parkbench::cli::setup_logging(flags.verbose);
  if (comm.size() > 1 && flags.list_planners)
    throw parkbench::mpi::CollectiveError(
        "--list-planners runs in one process; start it without "
        "mpirun");
  if (flags.list_planners) {
    for (const auto& e : parkbench::planner_entries())
      std::cout << e.name << "  " << e.description << '\n';
    return 0;
  }
  if (flags.planner.find(',') != std::string::npos)
    return compare_planners(app, flags, compare, comm, argc, argv);
  if (compare.paths_dir && (flags.suite || flags.sweep || flags.watch))
    throw parkbench::Error(
        "--paths-dir: writes the paths of a folder run (not with --suite, "
        "--sweep or --watch)");
  if (compare.paths_dir && flags.repeat.value_or(1) > 1)
    throw parkbench::Error(
        "--paths-dir: a path per case and seed is not kept (not with "
        "--repeat)");
  if (compare.budget_plot && (flags.suite || flags.sweep || flags.watch))
    throw parkbench::Error(
        "--budget-plot: draws a folder run (not with --suite, --sweep or "
        "--watch)");

  const std::string planner_name = flags.watch ? "rl" : flags.planner;
  json config = json::object();
  if (flags.config) config = parkbench::io::read_config_json(*flags.config);
  if (!config.is_object()) throw parkbench::Error("--config: expected a JSON object");
  if (flags.preset) config["preset"] = *flags.preset;
  if (flags.set) apply_overrides(config, *flags.set, "option --set");
  // --planner rl --policy FILE: shorthand for the RL planner's {"policy": FILE}.
  if (flags.policy) config["policy"] = *flags.policy;
  // Without a policy the RL planner uses the shipped one (cli::find_shipped_policy: the
  // checkout, the installed data directory).
  if (flags.watch) check_watch_flags(app, flags, comm);
  // The planners driven by a policy: rl, and rl_search, which searches with it.
  const bool policy_planner = planner_name == "rl" || planner_name == "rl_search";
  if (policy_planner && !config.contains("policy") && !flags.watch) {
    try {
      config["policy"] = parkbench::cli::find_shipped_policy();
    } catch (const parkbench::Error& e) {
      throw parkbench::Error("--planner " + planner_name + ": " + e.message());
    }
    spdlog::info("--planner {}: the shipped policy {}", planner_name,
                 config["policy"].get<std::string>());
  }
  // Before any work: no output may overwrite an input (cli::check_outputs).
  // (a suite names its own folders: no default is looked up for it)
  // (--print-config reads no scenarios and writes nothing)
  const fs::path dir = flags.suite || compare.print_config
                           ? fs::path()
                           : fs::path(parkbench::cli::scenario_folder(flags.scenarios));
  if (!compare.print_config) check_eval_outputs(flags, config, dir);
  std::vector<parkbench::cli::PathFlag> more_outputs;  // --paths-dir, --budget-plot
  if (compare.paths_dir) more_outputs.push_back({"--paths-dir", *compare.paths_dir, true});
  if (compare.budget_plot) more_outputs.push_back({"--budget-plot", *compare.budget_plot});
  if (!more_outputs.empty() && !compare.print_config) {
    parkbench::cli::check_outputs(more_outputs, {{"--scenarios", dir.string(), true}});
    parkbench::cli::prepare_outputs(more_outputs);
  }
  // --vehicle NAME: the planner's car ({"vehicle": {"preset": NAME}}, inside "env" for the
  // primitive expert) and the judge's; a planner that trained with a car keeps it.
  std::optional<parkbench::VehicleParams> vehicle;
  if (const auto& name = flags.vehicle) {
    try {
      vehicle = parkbench::VehicleParams::preset(*name);
    } catch (const parkbench::Error& e) {
      throw parkbench::Error("--vehicle: " + e.message());
    }
    if (policy_planner)
      throw parkbench::Error("--vehicle: the " + planner_name +
                             " planner drives the car its policy was trained with; --vehicle "
                             "applies to the search planners");
    json& target = planner_name == "primitive_astar" ? config["env"] : config;
    if (!target.contains("vehicle")) target["vehicle"] = json::object();
    if (!target["vehicle"].is_object())
      throw parkbench::Error("--vehicle: the config's 'vehicle' is not an object");
    target["vehicle"]["preset"] = *name;
  }
  // Build one planner up front, so that a bad config fails before any scenario is loaded.
  // (--watch: the first checkpoint, when it comes, is the policy.)
  try {
    if (!flags.watch) (void)parkbench::make_planner(planner_name, config);
  } catch (const parkbench::Error& e) {
    throw parkbench::Error((flags.config
                                ? "planner '" + planner_name + "' config from " + *flags.config
                                : "--planner " + planner_name) +
                           ": " + e.message());
  }
  if (compare.print_config) {  // every field, as a report's provenance records it
    if (comm.is_root())
      std::cout << parkbench::cli::resolved_settings(planner_name, config).dump(2) << '\n';
    return 0;
  }

  parkbench::eval::EvalOptions options;
  options.threads = flags.threads.value_or(1);
  options.plan.time_budget_s = flags.time_budget.value_or(options.plan.time_budget_s);
  if (vehicle) options.criteria.vehicle = *vehicle;
  parkbench::score::Perturbation& perturbation = options.perturbation;
  if (const auto& start = flags.perturb_start) {  // two finite numbers (kMetresDegrees)
    const std::vector<std::string> parts = split(*start, ',');
    perturbation.start_position_m =
        parkbench::cli::parse_double("option --perturb-start", parts[0]);
    perturbation.start_heading_deg =
        parkbench::cli::parse_double("option --perturb-start", parts[1]);
  }
  perturbation.point_noise_sigma_m = flags.point_noise.value_or(0.0);
  perturbation.keep_fraction = flags.keep_points.value_or(1.0);
  const std::uint64_t first_seed = flags.seed.value_or(1);
  const long repeats = flags.repeat.value_or(1);  // in [1, 1000]
  if (repeats > 1 && !perturbation.active())
    throw parkbench::Error("--repeat: without a perturbation every repeat is the same run");
  options.validate();
  if (flags.track) (void)tracking_options(flags, false);  // a bad --track-config fails now
  // The seed of randomised planners (OMPL's); the folder mode below sets it per repeat.
  options.plan.seed = first_seed;

  parkbench::cli::RunFacts facts;
  facts.planner = planner_name;
  facts.config = config;
  if (const auto preset = config.find("preset"); preset != config.end() && preset->is_string())
    facts.preset = preset->get<std::string>();
  facts.seed = first_seed;
  facts.repeat = repeats;
  facts.argv.assign(argv, argv + argc);

  if (flags.suite)
    return run_suite(app, flags, *flags.suite, planner_name, config, options, comm, facts);

  std::vector<parkbench::Scenario> scenarios = parkbench::load_scenario_dir(dir);
  if (flags.only) scenarios = only_scenarios(std::move(scenarios), *flags.only, dir);
  if (flags.spawn_stage) {
    scenarios = spawn_starts(scenarios, static_cast<int>(*flags.spawn_stage),
                             flags.spawns.value_or(parkbench::cli::kDefaultSpawns), first_seed);
    spdlog::info("{} starts spawned as curriculum stage {}", scenarios.size(), *flags.spawn_stage);
  }
  spdlog::info("{}: {} scenarios from {}, {} thread(s), budget {} s", planner_name,
               scenarios.size(), dir.string(), options.threads, options.plan.time_budget_s);

  if (flags.watch) {
    parkbench::cli::WatchOptions watch;
    watch.run_dir = *flags.watch;
    watch.period_s = flags.period.value_or(watch.period_s);
    spdlog::info("watching {}/checkpoints every {} s", watch.run_dir.string(), watch.period_s);
    parkbench::cli::watch_checkpoints(
        watch, [&](const std::string& policy, const std::string& label) {
          json with_policy = config;
          with_policy["policy"] = policy;
          return evaluate_repeats(comm, scenarios, planner_name, with_policy, options, repeats,
                                  first_seed, label)
              .report.summary;
        });
    return 0;
  }
  if (flags.sweep)
    return run_sweep(flags, *flags.sweep, scenarios, planner_name, config, options, repeats,
                     first_seed, comm, facts);
  Pooled pooled = evaluate_repeats(comm, scenarios, planner_name, config, options, repeats,
                                   first_seed, planner_name);
  if (!comm.is_root()) return 0;  // rank 0 writes the one table and the files
  parkbench::eval::EvalReport& report = pooled.report;
  const std::vector<std::size_t>& case_scenario = pooled.case_scenario;

  std::string label = flags.label.value_or(planner_name);
  if (!flags.label && flags.preset) label += " (" + *flags.preset + ")";
  report.label = label;
  report.cl = flags.cl.value_or("✗");
  report.chunking = flags.chunking.value_or("✗");
  if (const auto policy = config.find("policy"); policy != config.end() && policy->is_string()) {
    const Columns c = policy_columns(policy->get<std::string>());
    if (!flags.cl) report.cl = c.cl;
    if (!flags.chunking) report.chunking = c.chunking;
  }
  std::vector<parkbench::trajectory::TrackedCase> tracked;
  parkbench::trajectory::TrackSummary track_summary;
  if (flags.track) {
    std::vector<parkbench::Scenario> scenes;
    for (const std::size_t i : case_scenario) scenes.push_back(scenarios[i]);
    tracked = track_cases(std::move(scenes), report, options, flags,
                          flags.vehicle && *flags.vehicle == "tpcap");
    track_summary = parkbench::trajectory::summarize_tracking(tracked);
  }
  std::cout << parkbench::eval::format_table(
      {{label, report.summary, report.cl, report.chunking,
        flags.track ? parkbench::trajectory::track_column(track_summary) : ""}});
  if (flags.track)
    std::cout << "\ntracked (the planned successes driven in closed loop):\n\n"
              << parkbench::trajectory::format_track_table({{label, track_summary}})
              << "\ntracked failures (" << track_summary.planned - track_summary.tracked << "):\n"
              << parkbench::trajectory::format_track_failures(tracked);
  std::cout << "\nfailed cases (" << report.summary.n - report.summary.successes << "):\n";
  for (const auto& c : report.cases) {
    if (c.metrics.success) continue;
    std::string why = parkbench::to_string(c.metrics.status);
    if (c.metrics.status == parkbench::PlanStatus::Success)
      why += c.metrics.reached ? " but the path collides" : " but misses the target";
    if (c.start_kept) why += " (no clear shifted start: logged start used)";
    std::cout << "  " << c.scenario << "  " << why << "  (" << c.metrics.time_s << " s)  "
              << c.plan.message << '\n';
  }
  std::cout << std::flush;
  // The table is out before the files are written: a failed write loses nothing shown.
  if (flags.json) {
    json document = json::parse(parkbench::eval::report_to_json(report));
    if (flags.track)
      document["track"] =
          json::parse(parkbench::trajectory::tracking_to_json(track_summary, tracked));
    write_json(*flags.json, std::move(document), facts, options);
  }
  if (flags.csv)
    parkbench::cli::write_output({"--csv", *flags.csv},
                                 [&] { parkbench::eval::save_report_csv(report, *flags.csv); });
  if (const auto& svg_dir = flags.svg_dir) {
    // The folder was made before the work (cli::prepare_outputs).
    parkbench::cli::write_output({"--svg-dir", *svg_dir, true}, [&] {
      for (std::size_t k = 0; k < report.cases.size(); ++k) {
        const auto& c = report.cases[k];
        parkbench::Scenario shown = scenarios[case_scenario[k]];
        shown.start = c.start;
        const std::string stem =
            repeats > 1 ? c.scenario + "_seed" + std::to_string(first_seed + k / scenarios.size())
                        : c.scenario;
        parkbench::render::SvgOptions svg;
        svg.title = label + ": " + c.scenario + "  " + parkbench::to_string(c.metrics.status) +
                    (c.metrics.success ? "" : " (failed)");
        svg.path = c.plan.path;
        svg.expanded = c.plan.expanded;  // a search's expanded nodes, grey
        svg.footprints_every_m = 2.0;
        svg.draw_points = false;  // the polylines show the same contours at a fraction of the size
        parkbench::render::save_svg(parkbench::render::scenario_svg(shown, svg),
                                    fs::path(*svg_dir) / (stem + ".svg"));
        if (k < tracked.size() && tracked[k].planned) {  // --track: beside the path picture
          const auto& trajectory = tracked[k].trajectory;
          parkbench::io::write_file_atomically(
              fs::path(*svg_dir) / (stem + "_speed.svg"),
              parkbench::trajectory::speed_plot_svg(trajectory, c.scenario + ": speed"));
          parkbench::io::write_file_atomically(
              fs::path(*svg_dir) / (stem + "_curvature.svg"),
              parkbench::trajectory::curvature_plot_svg(trajectory, c.scenario + ": curvature"));
        }
      }
    });
  }
  if (compare.paths_dir) write_paths(*compare.paths_dir, report);
  if (compare.budget_plot)
    parkbench::cli::write_output({"--budget-plot", *compare.budget_plot}, [&] {
      parkbench::io::write_file_atomically(
          *compare.budget_plot,
          parkbench::cli::success_by_time_svg({{label, report}}, options.plan.time_budget_s,
                                              label + ": cases solved within the budget"));
    });
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return parkbench::cli::run_main(run, argc, argv); }
