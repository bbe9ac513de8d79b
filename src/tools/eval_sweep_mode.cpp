#include <spdlog/spdlog.h>

#include <iostream>
#include <map>
#include <utility>

#include "cli_common.hpp"
#include "eval_modes.hpp"
#include "eval_sweep.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/report.hpp"

namespace parkbench::cli {

using nlohmann::json;

namespace {

//! The report files a sweep does not write and the labels it makes itself.
void check_sweep_flags(const EvalFlags& flags) {
  for (const auto& [given, option] : {std::pair{flags.csv.has_value(), "--csv"},
                                      {flags.svg_dir.has_value(), "--svg-dir"},
                                      {flags.label.has_value(), "--label"},
                                      {flags.cl.has_value(), "--cl"},
                                      {flags.chunking.has_value(), "--chunking"}})
    if (given)
      throw Error(std::string("--sweep: ") + option +
                  " does not apply to a sweep (a row per setting, labelled by it)");
}

//! A sweep file read for one run: each setting's planner config, and the cases of each spawn
//! stage a setting names (spawned once per stage).
struct LoadedSweep {
  const EvalRun& run;
  const std::string& file;
  const std::vector<Scenario>& scenarios;  //!< the folder's cases
  Sweep sweep;
  std::vector<json> configs;                       //!< one per setting
  std::map<int, std::vector<Scenario>> spawned{};  //!< stage -> its cases

  const std::vector<Scenario>& cases_of(const SweepSetting& setting) const {
    return setting.spawn_stage ? spawned.at(*setting.spawn_stage) : scenarios;
  }

  //! A setting's --json report, with the stage its cases were spawned as (absent: logged
  //! starts) and the provenance of its own planner config and perturbation.
  json setting_report(const Pooled& pooled, std::size_t setting,
                      const eval::EvalOptions& run_options) const {
    json report = json::parse(eval::report_to_json(pooled.report));
    const SweepSetting& s = sweep.settings[setting];
    if (s.spawn_stage) report["spawn_stage"] = *s.spawn_stage;
    RunFacts facts = run.facts;
    facts.config = configs[setting];
    if (s.preset) facts.preset = *s.preset;
    report["provenance"] = provenance(facts, run_options);
    return report;
  }
};

//! Every setting's config (the command line's, with the setting's preset and overrides), each
//! checked before the first runs.
std::vector<json> setting_configs(const EvalRun& run, const std::string& file, const Sweep& sweep) {
  std::vector<json> configs;
  for (const SweepSetting& setting : sweep.settings) {
    json config = run.config;
    if (setting.preset) config["preset"] = *setting.preset;
    if (setting.set)
      apply_settings(config, *setting.set,
                     file + ": settings[" + std::to_string(configs.size()) + "].set (setting '" +
                         setting.label + "')");
    try {
      (void)make_planner(run.planner, config);
    } catch (const Error& e) {
      throw Error(file + ": setting '" + setting.label + "': " + e.message());
    }
    configs.push_back(std::move(config));
  }
  return configs;
}

//! The cases of each spawn stage the settings name, as --spawn-stage would give them.
void spawn_setting_cases(LoadedSweep& loaded) {
  const EvalFlags& flags = loaded.run.flags;
  for (const SweepSetting& setting : loaded.sweep.settings)
    if (setting.spawn_stage && !loaded.spawned.count(*setting.spawn_stage)) {
      if (flags.spawn_stage)
        throw Error("--sweep: --spawn-stage does not apply: setting '" + setting.label + "' of " +
                    loaded.file + " has its own spawn_stage");
      loaded.spawned[*setting.spawn_stage] =
          spawn_starts(loaded.scenarios, *setting.spawn_stage,
                       flags.spawns.value_or(kDefaultSpawns), loaded.run.first_seed);
    }
}

//! The robustness options a sweep with perturbations sets itself, a row each.
void check_perturbation_flags(const EvalFlags& flags, const std::string& file) {
  for (const auto& [given, option] : {std::pair{flags.perturb_start.has_value(), "--perturb-start"},
                                      {flags.point_noise.has_value(), "--point-noise"},
                                      {flags.keep_points.has_value(), "--keep-points"},
                                      {flags.repeat.has_value(), "--repeat"}})
    if (given)
      throw Error(std::string("--sweep: ") + option + " does not apply: " + file +
                  " has perturbations (a row each)");
}

//! With perturbations: a row per perturbation, a column per setting, each cell the successes
//! per seed.
int run_sweep_grid(const LoadedSweep& loaded) {
  const EvalRun& run = loaded.run;
  const std::vector<SweepSetting>& settings = loaded.sweep.settings;
  std::vector<std::vector<SweepCell>> cells;
  json reports = json::array();
  for (const SweepPerturbation& p : loaded.sweep.perturbations) {
    eval::EvalOptions perturbed = run.options;
    perturbed.perturbation = p.perturbation;
    cells.emplace_back();
    for (std::size_t i = 0; i < settings.size(); ++i) {
      const std::vector<Scenario>& setting_cases = loaded.cases_of(settings[i]);
      Pooled pooled =
          evaluate_repeats(run.comm, setting_cases, run.planner, loaded.configs[i], perturbed,
                           p.repeat, run.first_seed, p.label + " / " + settings[i].label);
      if (!run.comm.is_root()) continue;
      SweepCell cell;
      cell.cases_per_seed = setting_cases.size();
      const auto& cases = pooled.report.cases;  // seed after seed, scenarios in order
      for (std::size_t k = 0; k < cases.size(); ++k) {
        if (k % setting_cases.size() == 0) cell.successes.push_back(0);
        cell.successes.back() += cases[k].metrics.success ? 1 : 0;
      }
      cells.back().push_back(std::move(cell));
      pooled.report.label = settings[i].label;
      if (run.flags.json) {
        json one = loaded.setting_report(pooled, i, perturbed);
        one["perturbation"] = p.label;
        reports.push_back(std::move(one));
      }
    }
  }
  if (!run.comm.is_root()) return 0;
  std::cout << format_sweep_grid(loaded.sweep, cells) << std::flush;
  if (run.flags.json)
    write_json_report(*run.flags.json,
                      json{{"sweep", loaded.file}, {"planner", run.planner}, {"runs", reports}},
                      run.facts, run.options);
  return 0;
}

//! Without perturbations: a row per setting.
int run_sweep_rows(const LoadedSweep& loaded) {
  const EvalRun& run = loaded.run;
  const std::vector<SweepSetting>& settings = loaded.sweep.settings;
  std::vector<SweepRow> rows;
  json reports = json::array();
  for (std::size_t i = 0; i < settings.size(); ++i) {
    Pooled pooled =
        evaluate_repeats(run.comm, loaded.cases_of(settings[i]), run.planner, loaded.configs[i],
                         run.options, run.repeats, run.first_seed, settings[i].label);
    if (!run.comm.is_root()) continue;
    pooled.report.label = settings[i].label;
    rows.push_back({settings[i].label, pooled.report.summary});
    if (run.flags.json) reports.push_back(loaded.setting_report(pooled, i, run.options));
  }
  if (!run.comm.is_root()) return 0;
  std::cout << format_sweep_table(rows) << std::flush;
  if (run.flags.json)
    write_json_report(*run.flags.json,
                      json{{"sweep", loaded.file}, {"planner", run.planner}, {"settings", reports}},
                      run.facts, run.options);
  return 0;
}

}  // namespace

int run_sweep(const EvalRun& run, const std::string& file, const std::vector<Scenario>& scenarios) {
  check_sweep_flags(run.flags);
  Sweep sweep = load_sweep(file);
  std::vector<json> configs = setting_configs(run, file, sweep);
  LoadedSweep loaded{run, file, scenarios, std::move(sweep), std::move(configs)};
  spawn_setting_cases(loaded);
  if (!loaded.sweep.perturbations.empty()) check_perturbation_flags(run.flags, file);
  spdlog::info("sweep {}: {} settings of {} on {} scenarios", file, loaded.sweep.settings.size(),
               run.planner, scenarios.size());
  return loaded.sweep.perturbations.empty() ? run_sweep_rows(loaded) : run_sweep_grid(loaded);
}

}  // namespace parkbench::cli
