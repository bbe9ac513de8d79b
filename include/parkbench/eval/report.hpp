#pragma once
// Writing an evaluation: the JSON and CSV files of parkbench_eval and the table in the paper's
// layout (Method | Succ. (%) | Time (s) | Dist. (m) | Pivots).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "parkbench/eval/evaluation.hpp"

namespace parkbench::eval {

//! {"planner","n","success_rate","mean_time_s","mean_distance_m","mean_pivots",
//!  "median_time_s","p90_time_s","max_time_s",
//!  "cases":[{"scenario","success","status","time_s","distance_m","pivots","message"}]}
//! success_rate in [0, 1]; means and the time distribution over successful cases
//! (docs/report_schema.md).
std::string report_to_json(const EvalReport& report);

//! The plan times of a report's successful cases: median, 90th percentile (nearest rank) and
//! maximum [s]; all 0 without a success, as the means.
struct TimeDistribution {
  double median_s{0.0}, p90_s{0.0}, max_s{0.0};
};
TimeDistribution time_distribution(const EvalReport& report);

//! What every --json report records of how it was made (docs/report_schema.md): the version
//! of its schema, bumped when a key changes meaning (keys are only ever added).
inline constexpr int kReportSchemaVersion = 2;
//! The parkbench version and the git commit of the source tree, both fixed when CMake
//! configured the build ("unknown" outside a git checkout).
const char* parkbench_version();
const char* parkbench_git_commit();
//! SHA-256 (FIPS 180-4) of `bytes`, as 64 lower-case hex digits.
std::string sha256_hex(const std::string& bytes);
//! The machine: /proc/cpuinfo's first "model name" ("unknown" where there is none) and the
//! hardware threads std::thread::hardware_concurrency counts.
std::string cpu_model();
unsigned cpu_cores();
//! Now in UTC, ISO 8601 to the second ("2026-12-21T03:04:05Z").
std::string utc_now();
//! Header "scenario,success,status,time_s,distance_m,pivots,final_position_error_m,
//! final_heading_error_deg", one line per case.
std::string report_to_csv(const EvalReport& report);
//! Both written atomically (temp file + rename); throw parkbench::Error naming the path.
void save_report_json(const EvalReport& report, const std::filesystem::path& file);
void save_report_csv(const EvalReport& report, const std::filesystem::path& file);

//! Reads a file written by save_report_json back (summary, label, columns; cases are skipped).
//! Throws parkbench::Error naming the file and key on a malformed file.
EvalReport load_report_summary(const std::filesystem::path& file);

struct TableRow;
//! The table rows of any parkbench_eval --json file: a folder report (one row), a suite report
//! (a row per set, "LABEL: SET") or a sweep report (a row per setting, and perturbation). A row
//! is named by its label, else by its planner and preset; a report whose provenance names a
//! policy gets " [policy FILE SHA-256 prefix]", so that two rl runs with different policies
//! differ. Throws parkbench::Error naming the file and key on a malformed file.
std::vector<TableRow> load_table_rows(const std::filesystem::path& file);

struct TableRow {
  std::string method;
  score::Summary summary;
  std::string cl{}, chunking{};  //!< shown as columns when any row has them
  //! parkbench_eval --track's column (trajectory::track_column), last, when any row has one.
  std::string tracked{};
};
//! The Tracked column's cell: "TRACKED/PLANNED (RATE %), MAX_LATERAL m", the planned successes
//! also parked in closed loop (parkbench_eval --track) and the largest lateral error.
std::string tracked_cell(std::size_t tracked, std::size_t planned, double max_lateral_error_m);

//! A Markdown table in the paper's layout (Method | [CL | Chunking |] Succ. (%) | Time (s) |
//! Dist. (m) | Pivots): success in percent with one decimal, time with two decimals (four below
//! 0.1 s, so milliseconds stay visible), distance and pivots with one; "-" for the means of a
//! row with cases but no success. `first_column` heads the first column (a suite's "Set").
//! A last column "Tracked" when any row has one ("-" for a row without).
std::string format_table(const std::vector<TableRow>& rows,
                         const std::string& first_column = "Method");

}  // namespace parkbench::eval
