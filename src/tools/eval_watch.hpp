#pragma once
// parkbench_eval --watch RUN_DIR: scores a training run's checkpoints on the cases while it
// trains and keeps the best.
#include <filesystem>
#include <functional>
#include <string>

#include "parkbench/score/metrics.hpp"

namespace parkbench::cli {

struct WatchOptions {
  std::filesystem::path run_dir;
  double period_s{120.0};  //!< between looks at RUN_DIR/checkpoints [s]
};

//! Evaluates the checkpoint at `policy_file` (a snapshot of update `label`) on every case.
using EvaluateCheckpoint =
    std::function<score::Summary(const std::string& policy_file, const std::string& label)>;

//! Every period_s the newest checkpoint of RUN_DIR/checkpoints (copied first: the trainer may
//! delete it) is evaluated; a row goes to RUN_DIR/logged_starts.csv (update, successes, cases,
//! success_rate, distance_m, pivots) and to stdout, and the best so far (most successes, then
//! fewest pivots) to RUN_DIR/best.pbck, its score to RUN_DIR/best.txt (read back on a restart).
//! Returns once no `parkbench_train ... --out RUN_DIR` process has been seen for two periods
//! and the last checkpoint was evaluated.
void watch_checkpoints(const WatchOptions& options, const EvaluateCheckpoint& evaluate);

//! Whether a process runs `parkbench_train ... --out RUN_DIR` (its /proc/PID/cmdline).
bool trainer_running(const std::filesystem::path& run_dir);

}  // namespace parkbench::cli
