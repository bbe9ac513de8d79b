#pragma once
// What parkbench_eval's modes (eval_modes.hpp) share: one run's set-up as the command line gave
// it, one planner evaluated on the cases under several seeds, the cases themselves (--only,
// --spawn-stage), --track, the table's policy columns and the report files.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval_flags.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/mpi/communicator.hpp"
#include "parkbench/trajectory/tracked_evaluation.hpp"
#include "provenance.hpp"

namespace parkbench::cli {

//! One run of parkbench_eval with one planner, as the command line set it up.
struct EvalRun {
  const CLI::App& app;
  const EvalFlags& flags;
  std::string planner;    //!< registry name ("rl" for --watch)
  nlohmann::json config;  //!< the planner config: --config, --preset, --set, --policy, --vehicle
  eval::EvalOptions options;  //!< threads, budget, criteria, perturbation
  std::uint64_t first_seed;   //!< --seed: the first of the repeats' seeds
  long repeats;               //!< --repeat
  const mpi::Communicator& comm;
  RunFacts facts;  //!< for the reports' provenance
};

//! The table's CL and Chunking entries for a policy.
struct PolicyColumns {
  std::string cl, chunking;
};
//! From the chunking the policy was trained with and its training config's start stage (a run
//! that starts at the last stage has no curriculum).
PolicyColumns policy_columns(const std::string& file);

//! --track's settings: --track-config FILE's (or the defaults), with TPCAP's motion limits for
//! TPCAP cases unless the file sets "limits".
trajectory::TrackingOptions tracking_options(const EvalFlags& flags, bool tpcap_case);

//! --track: every planned success of `report` driven (trajectory/tracked_evaluation.hpp), each
//! from the start it was planned from.
std::vector<trajectory::TrackedCase> track_cases(std::vector<Scenario> scenes,
                                                 const eval::EvalReport& report,
                                                 const eval::EvalOptions& options,
                                                 const EvalFlags& flags, bool tpcap_case);

//! A --json report, stamped with how it was made (provenance.hpp), written atomically; an error
//! names --json.
void write_json_report(const std::string& file, nlohmann::json document, const RunFacts& facts,
                       const eval::EvalOptions& options);

//! One planner config on every scenario under `repeats` seeds (first_seed, first_seed + 1, ...),
//! the cases pooled into one report; rank 0 shows the progress.
struct Pooled {
  eval::EvalReport report;
  std::vector<std::size_t> case_scenario;  //!< report.cases[k] is scenarios[case_scenario[k]]
};
Pooled evaluate_repeats(const mpi::Communicator& comm, const std::vector<Scenario>& scenarios,
                        const std::string& planner_name, const nlohmann::json& config,
                        eval::EvalOptions options, long repeats, std::uint64_t first_seed,
                        const std::string& progress_label);

//! `count` cases of stage `stage` of the rollout curriculum (no replay of earlier stages), each
//! on a scenario drawn uniformly; the same cases for the same seed, named "SCENARIO#k".
std::vector<Scenario> spawn_starts(const std::vector<Scenario>& scenarios, int stage, long count,
                                   std::uint64_t seed);

//! The scenarios of --only (file stems), in the folder's order; throws naming those missing.
std::vector<Scenario> only_scenarios(std::vector<Scenario> scenarios, const std::string& only,
                                     const std::filesystem::path& dir);

//! --paths-dir DIR: each case's planned path as DIR/CASE.json (io::save_path's format, which
//! parkbench_render --path reads); an error names --paths-dir.
void write_paths(const std::string& dir, const eval::EvalReport& report);

}  // namespace parkbench::cli
