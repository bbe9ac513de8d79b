#pragma once
// parkbench_eval's command line: its flags, their texts and validation (CLI11, cli_common.hpp).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace parkbench::cli {

//! parkbench_eval's --help text before the options.
extern const char* const kEvalUsage;

//! --spawns when not given.
constexpr long kDefaultSpawns = 200;
//! The highest --spawn-stage (and sweep "spawn_stage"): the curriculum's last rollout stage.
int max_spawn_stage();

//! parkbench_eval's command line, parsed; unset optionals take the defaults in the help texts.
struct EvalFlags {
  std::string planner{"hybrid_astar"};
  std::optional<std::string> config, policy, preset, vehicle, scenarios, only, csv, json, svg_dir,
      label, cl, chunking, perturb_start, suite, sweep, watch, track_config;
  std::vector<std::string> set;  //!< every --set, applied in order
  std::optional<int> threads;
  std::optional<double> time_budget, point_noise, keep_points, period;
  std::optional<long> spawn_stage, spawns, repeat;
  std::optional<std::uint64_t> seed;
  bool list_planners{false}, verbose{false}, track{false};
};

//! Declares every flag of parkbench_eval on `app`, bound to `f`.
void declare_eval_flags(CLI::App& app, EvalFlags& f);

}  // namespace parkbench::cli
