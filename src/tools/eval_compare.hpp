#pragma once
// parkbench_eval --planner a,b,c: several planners on the same cases in one run, one table with a
// row per planner, one --json report with each planner's report and provenance, and
// --budget-plot: success against time budget, as Planner Arena draws it.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "parkbench/eval/evaluation.hpp"

namespace parkbench::cli {

//! parkbench_eval's flags beside eval_flags.hpp's: --budget-plot, --paths-dir, --print-config.
struct CompareFlags {
  std::optional<std::string> budget_plot, paths_dir;
  bool print_config{false};
};
//! Declares them on `app`.
void declare_compare_flags(CLI::App& app, CompareFlags& f);

//! One planner's report in a comparison.
struct Compared {
  std::string planner;
  eval::EvalReport report;
};

//! The share of cases (in %) each planner solved within a budget t, for t on a log scale from
//! 0.1 ms to `budget_s`: the cumulative distribution of the successful cases' plan times, as
//! Planner Arena's "success vs time" (a case's time is its completion time: what the planner
//! returned within its budget). SVG text.
std::string success_by_time_svg(const std::vector<Compared>& runs, double budget_s,
                                const std::string& title);

//! The planners of "--planner a,b,c": each a known planner, none twice; throws parkbench::Error
//! naming --planner otherwise.
std::vector<std::string> planner_list(const std::string& text);

}  // namespace parkbench::cli
