// parkbench_eval: runs a planner on every scenario of a folder and prints the paper's table
// (Method | Succ. (%) | Time (s) | Dist. (m) | Pivots), optionally writing JSON, CSV and SVGs.
// Under mpirun the ranks split the cases and rank 0 writes the one table and JSON, identical to
// one process except for the measured times (docs/cluster.md).
//
// This file turns the command line (eval_flags.hpp) into one run's set-up (EvalRun,
// eval_run.hpp) and hands it to a mode (eval_modes.hpp): a suite, a sweep, --watch, a folder, or
// several planners.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "eval_compare.hpp"
#include "eval_flags.hpp"
#include "eval_modes.hpp"
#include "eval_run.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/mpi/job.hpp"
#include "parkbench/mpi/rank_checks.hpp"
#include "provenance.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace parkbench;
using namespace parkbench::cli;

namespace {

//! The flags of one mode that another mode does not take.
void check_mode_flags(const EvalFlags& flags, const CompareFlags& compare) {
  if (compare.paths_dir && (flags.suite || flags.sweep || flags.watch))
    throw Error(
        "--paths-dir: writes the paths of a folder run (not with --suite, "
        "--sweep or --watch)");
  if (compare.paths_dir && flags.repeat.value_or(1) > 1)
    throw Error(
        "--paths-dir: a path per case and seed is not kept (not with "
        "--repeat)");
  if (compare.budget_plot && (flags.suite || flags.sweep || flags.watch))
    throw Error(
        "--budget-plot: draws a folder run (not with --suite, --sweep or "
        "--watch)");
}

//! --watch RUN_DIR: the rl planner on the folder, one process; no report files (the CSV in
//! RUN_DIR is its output).
void check_watch_flags(const CLI::App& app, const EvalFlags& flags, const mpi::Communicator& comm) {
  if (comm.size() > 1)
    throw mpi::CollectiveError("--watch runs in one process; start it without mpirun");
  if (app.count("--planner") && flags.planner != "rl")
    throw Error("--watch: scores a training run's checkpoints: --planner rl only");
  for (const char* option : {"--policy", "--suite", "--sweep", "--json", "--csv", "--svg-dir",
                             "--label", "--cl", "--chunking"})
    if (app.count(option))
      throw Error(std::string("--watch: ") + option +
                  " does not apply (RUN_DIR/logged_starts.csv gets a row per "
                  "checkpoint)");
}

//! The planners driven by a policy: rl, and rl_search, which searches with it.
bool is_policy_planner(const std::string& name) { return name == "rl" || name == "rl_search"; }

//! The planner config: --config's, with --preset, --set and --policy applied; a policy planner
//! without a policy gets the shipped one (cli::find_shipped_policy: the checkout, the installed
//! data directory).
json planner_config(const CLI::App& app, const EvalFlags& flags, const std::string& planner_name,
                    const mpi::Communicator& comm) {
  json config = json::object();
  if (flags.config) config = parkbench::io::read_config_json(*flags.config);
  if (!config.is_object()) throw Error("--config: expected a JSON object");
  if (flags.preset) config["preset"] = *flags.preset;
  for (const std::string& settings : flags.set) apply_settings(config, settings, "option --set");
  // --planner rl --policy FILE: shorthand for the RL planner's {"policy": FILE}.
  if (flags.policy) config["policy"] = *flags.policy;
  if (flags.watch) check_watch_flags(app, flags, comm);
  if (is_policy_planner(planner_name) && !config.contains("policy") && !flags.watch) {
    try {
      config["policy"] = find_shipped_policy();
    } catch (const Error& e) {
      throw Error("--planner " + planner_name + ": " + e.message());
    }
    spdlog::info("--planner {}: the shipped policy {}", planner_name,
                 config["policy"].get<std::string>());
  }
  return config;
}

//! The report files against every file the evaluation reads: the scenarios (or the suite's
//! sets, checked in run_suite), --config, the policy, --sweep; then --paths-dir and
//! --budget-plot against the scenarios. Every output is made ready before any work.
void check_eval_outputs(const EvalFlags& flags, const CompareFlags& compare, const json& config,
                        const fs::path& dir) {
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
  check_outputs(outputs, inputs);
  // Still before any work: the folders made and each output's place writable.
  prepare_outputs(outputs);
  std::vector<PathFlag> more_outputs;  // --paths-dir, --budget-plot
  if (compare.paths_dir) more_outputs.push_back({"--paths-dir", *compare.paths_dir, true});
  if (compare.budget_plot) more_outputs.push_back({"--budget-plot", *compare.budget_plot});
  if (!more_outputs.empty()) {
    check_outputs(more_outputs, {{"--scenarios", dir.string(), true}});
    prepare_outputs(more_outputs);
  }
}

//! --vehicle NAME: the planner's car ({"vehicle": {"preset": NAME}}, inside "env" for the
//! primitive expert) and the judge's; a planner that trained with a car keeps it.
std::optional<VehicleParams> apply_vehicle(const EvalFlags& flags, const std::string& planner_name,
                                           json& config) {
  if (!flags.vehicle) return std::nullopt;
  const std::string& name = *flags.vehicle;
  std::optional<VehicleParams> vehicle;
  try {
    vehicle = VehicleParams::preset(name);
  } catch (const Error& e) {
    throw Error("--vehicle: " + e.message());
  }
  if (is_policy_planner(planner_name))
    throw Error("--vehicle: the " + planner_name +
                " planner drives the car its policy was trained with; --vehicle "
                "applies to the search planners");
  json& target = planner_name == "primitive_astar" ? config["env"] : config;
  if (!target.contains("vehicle")) target["vehicle"] = json::object();
  if (!target["vehicle"].is_object())
    throw Error("--vehicle: the config's 'vehicle' is not an object");
  target["vehicle"]["preset"] = name;
  return vehicle;
}

//! --threads, --time-budget, the judge's --vehicle, the perturbation and the first seed; a bad
//! --track-config fails here, before any work.
eval::EvalOptions evaluation_options(const EvalFlags& flags,
                                     const std::optional<VehicleParams>& vehicle) {
  eval::EvalOptions options;
  options.threads = flags.threads.value_or(1);
  options.plan.time_budget_s = flags.time_budget.value_or(options.plan.time_budget_s);
  if (vehicle) options.criteria.vehicle = *vehicle;
  score::Perturbation& perturbation = options.perturbation;
  if (const auto& start = flags.perturb_start) {  // two finite numbers (kMetresDegrees)
    const std::vector<std::string> parts = split_list(*start, ',');
    perturbation.start_position_m = parse_double("option --perturb-start", parts[0]);
    perturbation.start_heading_deg = parse_double("option --perturb-start", parts[1]);
  }
  perturbation.point_noise_sigma_m = flags.point_noise.value_or(0.0);
  perturbation.keep_fraction = flags.keep_points.value_or(1.0);
  const long repeats = flags.repeat.value_or(1);  // in [1, 1000]
  if (repeats > 1 && !perturbation.active())
    throw Error("--repeat: without a perturbation every repeat is the same run");
  options.validate();
  if (flags.track) (void)tracking_options(flags, false);
  // The seed of randomised planners (OMPL's); the folder mode sets it per repeat.
  options.plan.seed = flags.seed.value_or(1);
  return options;
}

//! What the reports' provenance records of the run beyond its options.
RunFacts run_facts(const std::string& planner_name, const json& config, std::uint64_t first_seed,
                   long repeats, int argc, char** argv) {
  RunFacts facts;
  facts.planner = planner_name;
  facts.config = config;
  if (const auto preset = config.find("preset"); preset != config.end() && preset->is_string())
    facts.preset = preset->get<std::string>();
  facts.seed = first_seed;
  facts.repeat = repeats;
  facts.argv.assign(argv, argv + argc);
  return facts;
}

//! The folder's cases: its scenarios, those of --only, or with --spawn-stage starts spawned on
//! them.
std::vector<Scenario> folder_cases(const EvalRun& run, const fs::path& dir) {
  const EvalFlags& flags = run.flags;
  std::vector<Scenario> scenarios = load_scenario_dir(dir);
  if (flags.only) scenarios = only_scenarios(std::move(scenarios), *flags.only, dir);
  if (flags.spawn_stage) {
    scenarios = spawn_starts(scenarios, static_cast<int>(*flags.spawn_stage),
                             flags.spawns.value_or(kDefaultSpawns), run.first_seed);
    spdlog::info("{} starts spawned as curriculum stage {}", scenarios.size(), *flags.spawn_stage);
  }
  spdlog::info("{}: {} scenarios from {}, {} thread(s), budget {} s", run.planner, scenarios.size(),
               dir.string(), run.options.threads, run.options.plan.time_budget_s);
  return scenarios;
}

int run(int argc, char** argv) {
  CLI::App app;
  init_app(app, kEvalUsage);
  EvalFlags flags;
  declare_eval_flags(app, flags);
  CompareFlags compare;
  declare_compare_flags(app, compare);
  if (!parse(app, argc, argv)) return 0;
  const mpi::Communicator& comm = mpi::job();
  // Every rank must run the same evaluation.
  mpi::require_same_run(comm, command_line_text(argc, argv));
  setup_logging(flags.verbose);
  if (comm.size() > 1 && flags.list_planners)
    throw mpi::CollectiveError("--list-planners runs in one process; start it without mpirun");
  if (flags.list_planners) {
    for (const auto& e : planner_entries()) std::cout << e.name << "  " << e.description << '\n';
    return 0;
  }
  if (flags.planner.find(',') != std::string::npos)
    return compare_planners(app, flags, compare, comm, argc, argv);
  check_mode_flags(flags, compare);

  const std::string planner_name = flags.watch ? "rl" : flags.planner;
  json config = planner_config(app, flags, planner_name, comm);
  // Before any work: no output may overwrite an input (cli::check_outputs).
  // (a suite names its own folders: no default is looked up for it)
  // (--print-config reads no scenarios and writes nothing)
  const fs::path dir =
      flags.suite || compare.print_config ? fs::path() : fs::path(scenario_folder(flags.scenarios));
  if (!compare.print_config) check_eval_outputs(flags, compare, config, dir);
  const std::optional<VehicleParams> vehicle = apply_vehicle(flags, planner_name, config);
  // Build one planner up front, so that a bad config fails before any scenario is loaded.
  // (--watch: the first checkpoint, when it comes, is the policy.)
  try {
    if (!flags.watch) (void)make_planner(planner_name, config);
  } catch (const Error& e) {
    throw Error((flags.config ? "planner '" + planner_name + "' config from " + *flags.config
                              : "--planner " + planner_name) +
                ": " + e.message());
  }
  if (compare.print_config) {  // every field, as a report's provenance records it
    if (comm.is_root()) std::cout << resolved_settings(planner_name, config).dump(2) << '\n';
    return 0;
  }

  const std::uint64_t first_seed = flags.seed.value_or(1);
  const long repeats = flags.repeat.value_or(1);
  const EvalRun eval_run{app,
                         flags,
                         planner_name,
                         config,
                         evaluation_options(flags, vehicle),
                         first_seed,
                         repeats,
                         comm,
                         run_facts(planner_name, config, first_seed, repeats, argc, argv)};
  if (flags.suite) return run_suite(eval_run, *flags.suite);
  const std::vector<Scenario> scenarios = folder_cases(eval_run, dir);
  if (flags.watch) return run_watch(eval_run, scenarios);
  if (flags.sweep) return run_sweep(eval_run, *flags.sweep, scenarios);
  return run_folder(eval_run, compare, scenarios);
}

}  // namespace

int main(int argc, char** argv) { return run_main(run, argc, argv); }
