#pragma once
// Writing an evaluation: the JSON and CSV files of parkbench_eval and the table in the paper's
// layout (Method | Succ. (%) | Time (s) | Dist. (m) | Pivots).
#include <filesystem>
#include <string>
#include <vector>

#include "parkbench/eval/evaluation.hpp"

namespace parkbench::eval {

//! {"planner","n","success_rate","mean_time_s","mean_distance_m","mean_pivots",
//!  "cases":[{"scenario","success","status","time_s","distance_m","pivots","message"}]}
//! success_rate in [0, 1]; means over successful cases.
std::string report_to_json(const EvalReport& report);
//! Header "scenario,success,status,time_s,distance_m,pivots,final_position_error_m,
//! final_heading_error_deg", one line per case.
std::string report_to_csv(const EvalReport& report);
//! Both written atomically (temp file + rename); throw parkbench::Error naming the path.
void save_report_json(const EvalReport& report, const std::filesystem::path& file);
void save_report_csv(const EvalReport& report, const std::filesystem::path& file);

//! Reads a file written by save_report_json back (summary, label, columns; cases are skipped).
//! Throws parkbench::Error naming the file and key on a malformed file.
EvalReport load_report_summary(const std::filesystem::path& file);

struct TableRow {
  std::string method;
  Summary summary;
  std::string cl{}, chunking{};  //!< shown as columns when any row has them
  //! parkbench_eval --track's column (trajectory::track_column), last, when any row has one.
  std::string tracked{};
};
//! A Markdown table in the paper's layout (Method | [CL | Chunking |] Succ. (%) | Time (s) |
//! Dist. (m) | Pivots): success in percent with one decimal, time with two decimals (four below
//! 0.1 s, so milliseconds stay visible), distance and pivots with one; "-" for the means of a
//! row with cases but no success. `first_column` heads the first column (a suite's "Set").
//! A last column "Tracked" when any row has one ("-" for a row without).
std::string format_table(const std::vector<TableRow>& rows,
                         const std::string& first_column = "Method");

}  // namespace parkbench::eval
