#include "eval_run.hpp"

#include <spdlog/spdlog.h>

#include <set>
#include <utility>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/rank_evaluation.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/io/path_io.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/trajectory/trajectory_config_json.hpp"

namespace parkbench::cli {

namespace fs = std::filesystem;
using nlohmann::json;

PolicyColumns policy_columns(const std::string& file) {
  const parkbench::rl::Checkpoint c = parkbench::rl::load_checkpoint(file);
  PolicyColumns out;
  out.chunking = c.chunking.horizon <= 1 ? "✗"
                                         : "✓ (h = " + std::to_string(c.chunking.horizon) + ", " +
                                               parkbench::to_string(c.chunking.mode) + ")";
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

trajectory::TrackingOptions tracking_options(const EvalFlags& flags, bool tpcap_case) {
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

std::vector<trajectory::TrackedCase> track_cases(std::vector<Scenario> scenes,
                                                 const eval::EvalReport& report,
                                                 const eval::EvalOptions& options,
                                                 const EvalFlags& flags, bool tpcap_case) {
  for (std::size_t k = 0; k < scenes.size() && k < report.cases.size(); ++k)
    scenes[k].start = report.cases[k].start;
  const parkbench::trajectory::TrackingOptions track = tracking_options(flags, tpcap_case);
  return parkbench::trajectory::track_report(scenes, report, options.criteria, track,
                                             options.threads);
}

void write_json_report(const std::string& file, json document, const RunFacts& facts,
                       const eval::EvalOptions& options) {
  parkbench::cli::stamp(document, facts, options);
  parkbench::cli::write_output({"--json", file}, [&] {
    parkbench::io::write_file_atomically(file, document.dump(2) + "\n");
  });
}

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

std::vector<parkbench::Scenario> only_scenarios(std::vector<parkbench::Scenario> scenarios,
                                                const std::string& only, const fs::path& dir) {
  const std::vector<std::string> names = split_list(only, ',');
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

void write_paths(const std::string& dir, const parkbench::eval::EvalReport& report) {
  parkbench::cli::write_output({"--paths-dir", dir, true}, [&] {
    fs::create_directories(dir);  // a planner's folder under it (--planner a,b,c)
    for (const auto& c : report.cases)
      parkbench::io::save_path(c.plan.path, fs::path(dir) / (c.scenario + ".json"));
  });
}

}  // namespace parkbench::cli
