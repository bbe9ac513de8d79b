// parkbench_table: one table in the paper's layout (Method | CL | Chunking | Succ. (%) |
// Time (s) | Dist. (m) | Pivots) from several `parkbench_eval --json` files, optionally with the
// paper's own rows below for reference.
#include <iostream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/eval/report.hpp"

namespace parkbench {
namespace {

constexpr const char* kUsage = R"(usage: parkbench_table REPORT.json [REPORT.json ...] [--paper]

Prints one Markdown table from parkbench_eval --json files, in the given order: a row per
folder report, per set of a suite report ("LABEL: SET") and per setting of a sweep report.
Rows are named by their label, else planner (preset); a policy planner's row adds
[policy FILE SHA-256 prefix] from the report's provenance.
)";

//! The paper's Table 1 (51 ParkBench scenarios, logged starts, a laptop CPU, Python).
std::vector<eval::TableRow> paper_rows() {
  auto row = [](const char* method, const char* cl, const char* chunking, double success,
                double time, double distance, double pivots) {
    score::Summary s;
    s.success_rate = success;
    s.mean_time_s = time;
    s.mean_distance_m = distance;
    s.mean_pivots = pivots;
    return eval::TableRow{method, s, cl, chunking};
  };
  return {row("Hybrid A* (paper)", "✗", "✗", 0.471, 0.42, 22.3, 3.2),
          row("PPO (paper)", "✓", "✗", 0.627, 0.72, 21.7, 53.4),
          row("PPO (paper)", "✓", "✓ (h = 4)", 0.922, 0.20, 19.2, 4.3)};
}

int table_main(int argc, char** argv) {
  CLI::App app;
  cli::init_app(app, kUsage);
  std::vector<std::string> files;
  bool paper = false;
  app.add_option("REPORT.json", files, "parkbench_eval --json files (folder, suite, sweep)")
      ->required()
      ->type_name("")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--paper", paper,
               "append the paper's Table 1 rows (marked \"paper\") for reference");
  if (!cli::parse(app, argc, argv)) return 0;
  std::vector<eval::TableRow> rows;
  for (const std::string& file : files)
    for (eval::TableRow& row : eval::load_table_rows(file)) rows.push_back(std::move(row));
  if (paper)
    for (eval::TableRow& row : paper_rows()) rows.push_back(std::move(row));
  std::cout << eval::format_table(rows);
  return 0;
}

}  // namespace
}  // namespace parkbench

int main(int argc, char** argv) {
  return parkbench::cli::run_main(parkbench::table_main, argc, argv);
}
