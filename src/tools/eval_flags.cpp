#include "eval_flags.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/eval/planner_registry.hpp"

namespace parkbench::cli {

const char* const kEvalUsage = R"(usage: parkbench_eval --planner NAME [options]
       parkbench_eval --planner NAME --suite NAME|FILE [options]
       parkbench_eval --planner NAME --sweep FILE [options]

Plans every scenario of a folder from its logged start pose and reports success rate, planning
time, travel distance and pivots (means over successful cases), as the paper's Table 1.
)";

namespace {

//! "M,DEG": two finite numbers, M in [0, 10] and DEG in [0, 180] (score::Perturbation's bounds,
//! checked here so that the message names the flag, not the field).
const CLI::Validator kMetresDegrees(
    [](std::string& text) -> std::string {
      const auto comma = text.find(',');
      double m = 0.0, deg = 0.0;
      try {
        if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
          throw Error("");
        m = parse_double("M", text.substr(0, comma));
        deg = parse_double("DEG", text.substr(comma + 1));
      } catch (const Error&) {
        return "expected M,DEG (two finite numbers), got '" + text + "'";
      }
      if (!(m >= 0.0 && m <= 10.0)) return "'" + text + "': M must be in [0, 10] m";
      if (!(deg >= 0.0 && deg <= 180.0)) return "'" + text + "': DEG must be in [0, 180] deg";
      return "";
    },
    "");

//! A number in [lo, hi] (`open_lo`: in (lo, hi]); FiniteNumber ran first.
CLI::Validator number_in(double lo, double hi, bool open_lo = false) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const double v = std::strtod(text.c_str(), nullptr);
        if ((open_lo ? v > lo : v >= lo) && v <= hi) return "";
        char range[64];
        std::snprintf(range, sizeof range, "%s%g, %g]", open_lo ? "(" : "[", lo, hi);
        return "'" + text + "' must be in " + range;
      },
      "");
}

//! NAME or NAME,NAME,..: each one of `planners`, with CLI::IsMember's message ("x not in
//! {a,b}"); several names compare planners (eval_compare.hpp).
CLI::Validator planner_names(std::vector<std::string> planners) {
  return CLI::Validator(
      [planners](std::string& text) -> std::string {
        std::string known;
        for (const std::string& p : planners) known += (known.empty() ? "" : ",") + p;
        std::size_t begin = 0;
        while (begin <= text.size()) {
          const std::size_t end = std::min(text.find(',', begin), text.size());
          const std::string name = text.substr(begin, end - begin);
          if (std::find(planners.begin(), planners.end(), name) == planners.end())
            return name + " not in {" + known + "}";
          begin = end + 1;
        }
        return "";
      },
      "");
}

}  // namespace

int max_spawn_stage() { return static_cast<int>(CurriculumConfig{}.stages.size()) - 1; }

void declare_eval_flags(CLI::App& app, EvalFlags& f) {
  std::vector<std::string> planners;
  for (const auto& e : planner_entries()) planners.push_back(e.name);
  app.add_option("--planner", f.planner,
                 "planner to run (see --list-planners); default hybrid_astar;\n"
                 "A,B,..: several, each with its defaults, on the same cases, one table")
      ->type_name("NAME")
      ->check(planner_names(planners));
  add_config(app, f.config, "planner config, JSON (keys as in the config struct)");
  add_input_file(app, "--policy", f.policy,
                 "RL planner: the checkpoint or exported policy (config key \"policy\");\n"
                 "default the shipped models/generalist/policy.pbck, looked up in\n"
                 "the working directory, then in the installed share/parkbench/");
  app.add_option("--preset", f.preset,
                 "named planner config: default, paper, paper_new or headroom (Hybrid A*;\n"
                 "headroom: room for a car to track, docs/planners.md); greedy,\n"
                 "unmasked, shielded, shielded_shot, retry or clearance (rl: greedy under the\n"
                 "action mask, without it, the safety shield, the goal shot, sampled retries,\n"
                 "3 cm from obstacles with the exact goal shot; docs/environment.md \"Action\n"
                 "masks\", docs/results.md "
                 "\"Test-time aids\"); default or clearance (rl_search, docs/rl_search.md)")
      ->type_name("NAME");
  add_settings(app, f.set,
               "override config keys, values in JSON (nested keys with '/':\n"
               "--set xy_resolution_m=1.0,vehicle/max_steer_deg=30");
  app.add_option("--vehicle", f.vehicle,
                 "the car, parkbench (default) or tpcap: the planner's and the judge's\n"
                 "(not for rl, whose policy fixes its car)")
      ->type_name("NAME");
  add_scenarios(app, f.scenarios,
                "scenario folder; default the first folder of $PARKBENCH_DATA,\n"
                "data/parkbench/rear_in (scripts/download_data.sh parkbench),\n"
                "../shared/parkbench/rear_in, scenarios/");
  app.add_option("--only", f.only, "only the scenarios with these names (file stems)")
      ->type_name("A[,B..]");
  add_threads(app, f.threads, "cases planned in parallel (default 1); each case's time is its own");
  app.add_option("--time-budget", f.time_budget, "planning time budget per case [s] (default 10)")
      ->type_name("S")
      ->transform(FiniteNumber)
      ->check(Positive);
  app.add_option("--csv", f.csv, "per-case CSV")->type_name("FILE");
  app.add_option("--json", f.json, "summary and per-case results, JSON")->type_name("FILE");
  app.add_option("--svg-dir", f.svg_dir, "one SVG per case with the planned path")
      ->type_name("DIR");
  app.add_option("--label", f.label, "method name in the table (default: planner[/preset])")
      ->type_name("TEXT");
  app.add_option("--cl", f.cl,
                 "the table's CL column (default: from the policy's training config for\n"
                 "rl, \"✗\" otherwise)")
      ->type_name("TEXT");
  app.add_option("--chunking", f.chunking,
                 "the table's Chunking column (default: from the policy for rl, \"✗\")")
      ->type_name("TEXT");

  const std::string starts =
      "curriculum starts instead of the logged ones (how well a policy generalises)";
  const long max_stage = max_spawn_stage();
  app.add_option("--spawn-stage", f.spawn_stage,
                 "start from poses spawned as curriculum stage K (1-" + std::to_string(max_stage) +
                     ": rolled out of the\ntarget, docs/training_envs.md), on scenarios drawn "
                     "uniformly\n(the last stage is the logged starts)")
      ->type_name("K")
      ->transform(Integer)
      ->check(in_range(1, max_stage))
      ->group(starts);
  app.add_option("--spawns", f.spawns,
                 "how many such cases (default " + std::to_string(kDefaultSpawns) + ")")
      ->type_name("N")
      ->transform(Integer)
      ->check(in_range(1, 100000))
      ->group(starts);

  const std::string robustness =
      "robustness (the planner sees a perturbed scene; success is judged in the true one)";
  app.add_option("--perturb-start", f.perturb_start,
                 "shift each start by up to +-M m in x and y and +-D deg in heading\n"
                 "(redrawn until collision-free)")
      ->type_name("M,D")
      ->check(kMetresDegrees)
      ->group(robustness);
  app.add_option("--point-noise", f.point_noise,
                 "Gaussian noise of sigma S m on every obstacle point the planner sees")
      ->type_name("S")
      ->transform(FiniteNumber)
      ->check(number_in(0.0, 2.0))
      ->group(robustness);
  app.add_option("--keep-points", f.keep_points,
                 "the planner sees each obstacle point with probability F")
      ->type_name("F")
      ->transform(FiniteNumber)
      ->check(number_in(0.0, 1.0, true))
      ->group(robustness);
  add_seed(app, f.seed,
           "seed of the spawns, the first perturbation and randomised planners\n"
           "(OMPL's; default 1)")
      ->group(robustness);
  app.add_option("--repeat", f.repeat,
                 "evaluate N seeds (S, S+1, ...) and pool their cases (default 1)")
      ->type_name("N")
      ->transform(Integer)
      ->check(in_range(1, 1000))
      ->group(robustness);
  app.add_option("--suite", f.suite,
                 "evaluate on every set of a suite (docs/suite.md) and print a row per\n"
                 "set; NAME is looked up as configs/suites/NAME.json (working directory,\n"
                 "source tree, install share dir), e.g. --suite generalisation. Takes\n"
                 "--threads, --time-budget, --json, --label and the robustness options")
      ->type_name("NAME|FILE");
  add_input_file(
      app, "--sweep", f.sweep,
      "evaluate the folder under each setting of FILE (JSON: {\"settings\": [{\"label\": ..,\n"
      "\"preset\": .., \"set\": \"K=V,..\", \"spawn_stage\": K}, ..]}, on top of --preset/--set;\n"
      "spawn_stage: that setting's cases as --spawn-stage K gives them) and print a row per\n"
      "setting; --json FILE gets every setting's report (configs/sweeps/, docs/results.md)")
      ->excludes("--suite");
  app.add_option("--watch", f.watch,
                 "score a training run's checkpoints while it trains (--planner rl): every\n"
                 "--period S (default 120) the newest of RUN_DIR/checkpoints is evaluated, a row\n"
                 "goes to RUN_DIR/logged_starts.csv (parkbench_curve ... --x updates draws it)\n"
                 "and the best so far (most successes, then fewest pivots) to RUN_DIR/best.pbck;\n"
                 "ends when the trainer (parkbench_train ... --out RUN_DIR) has been gone for\n"
                 "two periods")
      ->type_name("RUN_DIR")
      ->check(CLI::ExistingDirectory.description(""));
  app.add_option("--period", f.period, "with --watch: seconds between looks (default 120)")
      ->type_name("S")
      ->transform(FiniteNumber)
      ->check(at_least(0.0))
      ->needs("--watch");
  app.add_flag("--track", f.track,
               "drive every planned success: smooth it, time it, track it in closed loop\n"
               "and judge the driven path (docs/trajectory.md); adds a Tracked column and\n"
               "a tracking table, --json gets \"track\", --svg-dir speed and curvature plots")
      ->excludes("--sweep")
      ->excludes("--watch");
  add_input_file(
      app, "--track-config", f.track_config,
      "with --track: smoother, limits, trajectory and tracker settings, JSON\n"
      "({\"smoother\": {\"margin_m\": 0.05}, \"tracker\": {\"kind\": \"pure_pursuit\"}},\n"
      "docs/trajectory.md); \"limits\" there replaces TPCAP's for TPCAP cases")
      ->needs("--track");
  app.add_flag("--list-planners", f.list_planners, "print the known planners and exit");
  add_verbose(app, f.verbose);
}

}  // namespace parkbench::cli
