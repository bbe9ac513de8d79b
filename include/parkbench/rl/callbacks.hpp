#pragma once
// Ready-made Trainer callbacks (ensmallen style: pass any number to Trainer::train()).
// None of them configures logging: a CLI prints format_progress() with its own logger.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "parkbench/rl/trainer.hpp"

namespace parkbench::rl {

//! One human-readable line: stage, env steps, steps/s, ETA, success, return, length, losses,
//! entropy and approx-KL.
std::string format_progress(const TrainProgress& progress);

//! Column names of ProgressCsv, comma-separated. With automatic-curriculum groups, three
//! columns per group follow (<name>:stage, <name>:success, <name>:share); with validation,
//! val_update, val_success, val_best, val_best_update and val:<name> per validation group.
std::string progress_csv_header(const std::vector<std::string>& groups = {},
                                const std::vector<std::string>& validation_groups = {},
                                bool validation = false);
//! One row; its extra columns follow progress.groups and progress.validation (when
//! `validation`), matching the header made for the same run.
std::string progress_csv_row(const TrainProgress& progress, bool validation = false);

//! Calls a function after each update (e.g. to log format_progress()).
class OnUpdate : public TrainCallback {
public:
  explicit OnUpdate(std::function<void(const TrainProgress&)> fn) : fn_(std::move(fn)) {}
  bool on_update(Trainer&, const TrainProgress& progress) override {
    fn_(progress);
    return false;
  }

private:
  std::function<void(const TrainProgress&)> fn_;
};

//! Appends one row per update to a CSV file (header written when the file is new or empty), so
//! that a resumed run continues the same file. A run killed after its last checkpoint logged
//! updates that the resumed run does again, and maybe half a row: at its first update the file
//! is cut back (atomically) to the complete rows before that update. Throws parkbench::Error if
//! the file cannot be opened.
class ProgressCsv : public TrainCallback {
public:
  explicit ProgressCsv(const std::filesystem::path& file);
  //! With the trainer's scene groups and validation columns (progress_csv_header).
  ProgressCsv(const std::filesystem::path& file, const Trainer& trainer);
  bool on_update(Trainer&, const TrainProgress& progress) override;

private:
  void drop_rows_from(std::int64_t update);

  std::filesystem::path file_;
  std::ofstream out_;
  bool validation_{false};
  bool first_{true};
};

//! Saves trainer.checkpoint() atomically to RUN_DIR/checkpoints/update_N.pbck at every boundary
//! and when training stops, keeping the newest `keep` files (0 = all); on train end also exports
//! the policy to RUN_DIR/policy.pbck. When a validation beats every earlier one it exports the
//! policy to RUN_DIR/best.pbck (model selection on the validation scenes). On construction it
//! deletes the temp files a killed writer left in RUN_DIR/checkpoints (update_N.pbck.tmp.PID:
//! never a checkpoint, but they pile up).
class SaveCheckpoints : public TrainCallback {
public:
  SaveCheckpoints(std::filesystem::path run_dir, std::string config_json = "", int keep = 3);
  void on_checkpoint(Trainer& trainer) override;
  bool on_update(Trainer& trainer, const TrainProgress& progress) override;
  void on_train_end(Trainer& trainer, const TrainProgress& progress) override;
  const std::filesystem::path& last_saved() const { return last_; }

private:
  std::filesystem::path run_dir_, last_;
  std::string config_json_;
  int keep_;
};

//! Stops at the next update once `flag` is set (e.g. by a SIGINT/SIGTERM handler).
class StopFlag : public TrainCallback {
public:
  explicit StopFlag(const std::atomic<bool>& flag) : flag_(flag) {}
  bool on_update(Trainer&, const TrainProgress&) override { return flag_.load(); }

private:
  const std::atomic<bool>& flag_;
};

//! Stops after a number of updates (counted from the start of this train() call).
class StopAfterUpdates : public TrainCallback {
public:
  explicit StopAfterUpdates(std::int64_t updates) : updates_(updates) {}
  void on_train_begin(Trainer&) override { seen_ = 0; }
  bool on_update(Trainer&, const TrainProgress&) override { return ++seen_ >= updates_; }

private:
  std::int64_t updates_, seen_{0};
};

//! Stops once the wall time of this train() call exceeds `seconds`.
class StopAfterSeconds : public TrainCallback {
public:
  explicit StopAfterSeconds(double seconds) : seconds_(seconds) {}
  bool on_update(Trainer&, const TrainProgress& progress) override {
    return progress.elapsed_s >= seconds_;
  }

private:
  double seconds_;
};

//! Stops once the curriculum window holds at least `min_window` episodes with a success rate of
//! at least `threshold` (in the stage training is in).
class StopAtSuccess : public TrainCallback {
public:
  StopAtSuccess(double threshold, int min_window)
      : threshold_(threshold), min_window_(min_window) {}
  bool on_update(Trainer&, const TrainProgress& progress) override {
    return progress.window >= min_window_ && progress.success_rate >= threshold_;
  }

private:
  double threshold_;
  int min_window_;
};

}  // namespace parkbench::rl
