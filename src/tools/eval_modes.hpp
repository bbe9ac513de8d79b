#pragma once
// parkbench_eval's modes, each one planner on its cases (the set-up is EvalRun's, eval_run.hpp):
// a suite's sets, a sweep file's settings, a training run's checkpoints (--watch) and a folder of
// scenarios; and several planners on one folder.
#include <filesystem>
#include <string>
#include <vector>

#include "eval_compare.hpp"
#include "eval_run.hpp"
#include "parkbench/core/scenario.hpp"

namespace parkbench::cli {

//! --suite NAME|FILE: the planner on every set of the suite, a table row per set; --json gets
//! the suite report (with each set's "track" under --track).
int run_suite(const EvalRun& run, const std::string& suite_arg);

//! --sweep FILE: the cases under each setting of FILE (eval_sweep.hpp), a Markdown row per
//! setting, or with the file's perturbations a row per perturbation and a column per setting;
//! --json FILE gets every run's report. A setting with a spawn stage runs on the cases
//! --spawn-stage would give (spawned once per stage).
int run_sweep(const EvalRun& run, const std::string& file, const std::vector<Scenario>& scenarios);

//! --watch RUN_DIR: the training run's checkpoints scored on the cases as they come
//! (eval_watch.hpp).
int run_watch(const EvalRun& run, const std::vector<Scenario>& scenarios);

//! The folder run: the paper's table row, the failed cases, then the files asked for (--json,
//! --csv, --svg-dir, --paths-dir, --budget-plot). `scenarios` are the cases as planned (after
//! --only and --spawn-stage).
int run_folder(const EvalRun& run, const CompareFlags& compare,
               const std::vector<Scenario>& scenarios);

//! --planner a,b,c: each planner with its defaults on the same folder, one table with a row per
//! planner; --json gets every planner's report and provenance, --budget-plot the success against
//! the time budget, --paths-dir a folder of paths per planner. Sets up its own run: the flags
//! that apply to one planner only are refused.
int compare_planners(const CLI::App& app, const EvalFlags& flags, const CompareFlags& compare,
                     const mpi::Communicator& comm, int argc, char** argv);

}  // namespace parkbench::cli
