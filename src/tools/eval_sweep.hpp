#pragma once
// parkbench_eval --sweep FILE: a list of planner settings evaluated one after the other on the
// same cases, one Markdown row each (docs/results.md, "Test-time aids";
// configs/sweeps/test_time_aids.json).
#include <optional>
#include <string>
#include <vector>

#include "parkbench/eval/metrics.hpp"

namespace parkbench::cli {

//! One setting: applied on top of the command line's --config/--preset/--set.
struct SweepSetting {
  std::string label;                  //!< the row's name
  std::optional<std::string> preset;  //!< replaces the planner config's "preset"
  std::optional<std::string> set;     //!< overrides as --set takes them: "K=V,K=V"
};

//! The settings of a sweep file, {"settings": [{"label": .., "preset": .., "set": ..}, ...]};
//! throws parkbench::Error naming the file, the entry and the key.
std::vector<SweepSetting> load_sweep(const std::string& file);

struct SweepRow {
  std::string label;
  eval::Summary summary;
};

//! "| setting | success | time (ms) | distance (m) | pivots |" and a row per setting; the means
//! over the successes, "-" where none succeeded.
std::string format_sweep_table(const std::vector<SweepRow>& rows);

}  // namespace parkbench::cli
