// parkbench_eval --planner a,b,c (eval_modes.hpp): each planner with its defaults on the same
// cases, one table (a row per planner), --json with every planner's report and provenance,
// --budget-plot, --paths-dir with a folder per planner.
#include <spdlog/spdlog.h>

#include <iostream>
#include <utility>

#include "cli_common.hpp"
#include "eval_modes.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/scenario_io.hpp"

namespace parkbench::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

//! The flags that apply to one planner only are refused; the outputs are checked against the
//! inputs and made ready. Returns the scenario folder.
fs::path check_compare_flags(const CLI::App& app, const EvalFlags& flags,
                             const CompareFlags& compare) {
  for (const char* option :
       {"config", "preset", "set", "suite", "sweep", "watch", "track", "track-config", "label",
        "cl", "chunking", "csv", "svg-dir", "repeat", "spawn-stage", "spawns", "perturb-start",
        "point-noise", "keep-points"})
    if (const CLI::Option* o = app.get_option_no_throw(std::string("--") + option);
        o && o->count() > 0)
      throw Error("--planner " + flags.planner + ": --" + option +
                  " applies to one planner (several planners run with their "
                  "defaults; run one planner per call for other settings)");
  const fs::path dir = scenario_folder(flags.scenarios);
  std::vector<PathFlag> outputs;
  if (flags.json) outputs.push_back({"--json", *flags.json});
  if (compare.budget_plot) outputs.push_back({"--budget-plot", *compare.budget_plot});
  if (compare.paths_dir) outputs.push_back({"--paths-dir", *compare.paths_dir, true});
  std::vector<PathFlag> inputs{
      {flags.scenarios ? "--scenarios" : "--scenarios (default)", dir.string(), true}};
  if (flags.policy) inputs.push_back({"--policy", *flags.policy});
  check_outputs(outputs, inputs);
  prepare_outputs(outputs);
  return dir;
}

//! --threads, --time-budget, --vehicle (the judge's car) and --seed.
eval::EvalOptions compare_options(const EvalFlags& flags) {
  eval::EvalOptions options;
  options.threads = flags.threads.value_or(1);
  options.plan.time_budget_s = flags.time_budget.value_or(options.plan.time_budget_s);
  if (flags.vehicle) {
    try {
      options.criteria.vehicle = VehicleParams::preset(*flags.vehicle);
    } catch (const Error& e) {
      throw Error("--vehicle: " + e.message());
    }
  }
  options.plan.seed = flags.seed.value_or(1);
  options.validate();
  return options;
}

//! Each planner's config: its defaults, --policy (or the shipped one) for the policy planners,
//! --vehicle for the others; each built once so that a bad one fails before any work.
std::vector<json> compare_configs(const std::vector<std::string>& planners,
                                  const EvalFlags& flags) {
  std::vector<json> configs;
  for (const std::string& name : planners) {
    json config = json::object();
    const bool policy_planner = name == "rl" || name == "rl_search";
    try {
      if (policy_planner) config["policy"] = flags.policy ? *flags.policy : find_shipped_policy();
      if (flags.vehicle && policy_planner)
        throw Error("--vehicle: the " + name +
                    " planner drives the car its policy was trained with");
      if (flags.vehicle)
        (name == "primitive_astar" ? config["env"] : config)["vehicle"]["preset"] = *flags.vehicle;
      (void)make_planner(name, config);
    } catch (const Error& e) {
      throw Error("--planner " + name + ": " + e.message());
    }
    configs.push_back(std::move(config));
  }
  return configs;
}

}  // namespace

int compare_planners(const CLI::App& app, const EvalFlags& flags, const CompareFlags& compare,
                     const mpi::Communicator& comm, int argc, char** argv) {
  const std::vector<std::string> planners = planner_list(flags.planner);
  const fs::path dir = check_compare_flags(app, flags, compare);
  const eval::EvalOptions options = compare_options(flags);
  const std::uint64_t first_seed = options.plan.seed;
  const std::vector<json> configs = compare_configs(planners, flags);
  std::vector<Scenario> scenarios = load_scenario_dir(dir);
  if (flags.only) scenarios = only_scenarios(std::move(scenarios), *flags.only, dir);
  spdlog::info("{} planners on {} scenarios from {}, {} thread(s), budget {} s", planners.size(),
               scenarios.size(), dir.string(), options.threads, options.plan.time_budget_s);

  std::vector<Compared> runs;
  std::vector<eval::TableRow> rows;
  json reports = json::array();
  for (std::size_t i = 0; i < planners.size(); ++i) {
    Pooled pooled = evaluate_repeats(comm, scenarios, planners[i], configs[i], options, 1,
                                     first_seed, planners[i]);
    if (!comm.is_root()) continue;
    eval::EvalReport& report = pooled.report;
    report.label = planners[i];
    report.cl = report.chunking = "✗";
    if (const auto policy = configs[i].find("policy"); policy != configs[i].end()) {
      const PolicyColumns c = policy_columns(policy->get<std::string>());
      report.cl = c.cl;
      report.chunking = c.chunking;
    }
    rows.push_back({report.label, report.summary, report.cl, report.chunking});
    RunFacts facts;
    facts.planner = planners[i];
    facts.config = configs[i];
    facts.seed = first_seed;
    facts.argv.assign(argv, argv + argc);
    json one = json::parse(eval::report_to_json(report));
    one["provenance"] = provenance(facts, options);
    reports.push_back(std::move(one));
    runs.push_back({planners[i], std::move(report)});
  }
  if (!comm.is_root()) return 0;
  std::cout << eval::format_table(rows);
  for (const auto& run : runs)
    std::cout << "\n"
              << run.planner << ": failed " << run.report.summary.n - run.report.summary.successes
              << " of " << run.report.summary.n;
  std::cout << '\n' << std::flush;
  // The table is out before the files are written.
  if (flags.json) {
    RunFacts facts;
    facts.planner = flags.planner;
    facts.seed = first_seed;
    facts.argv.assign(argv, argv + argc);
    write_json_report(*flags.json, json{{"planners", planners}, {"runs", std::move(reports)}},
                      facts, options);
  }
  if (compare.budget_plot)
    write_output({"--budget-plot", *compare.budget_plot}, [&] {
      io::write_file_atomically(
          *compare.budget_plot,
          success_by_time_svg(
              runs, options.plan.time_budget_s,
              "cases solved within the budget, " + std::to_string(scenarios.size()) + " cases"));
    });
  if (compare.paths_dir)
    for (const auto& run : runs)
      write_paths((fs::path(*compare.paths_dir) / run.planner).string(), run.report);
  return 0;
}

}  // namespace parkbench::cli
