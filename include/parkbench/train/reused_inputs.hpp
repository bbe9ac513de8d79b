#pragma once
// A fresh run that starts from another run folder's expensive inputs (parkbench_train --reuse):
// the generated scene sets (minutes of solvability checks) and the expert's demonstrations (the
// recipe's take about 45 minutes of search). Only what the new config would make the same way
// is taken, so the run is the one it would have been without them, bit for bit.
#include <filesystem>
#include <string>

#include "parkbench/rl/train_config.hpp"

namespace parkbench::train {

//! What reuse_run_inputs() took.
struct ReusedInputs {
  int scene_sets{0};           //!< set_*.bin files copied (each is read only for its own request)
  bool demonstrations{false};  //!< demonstrations.json and demos/ parts copied
  std::string why_not{};       //!< when not: why the demonstrations were left behind
};

//! Copies the inputs of run folder `from` that `config` would make the same way into `run_dir`,
//! a fresh run folder (atomically, file by file):
//! - every generated scene set: each file carries the request it was made for
//!   (train/scene_cache.hpp), so a set the config asks for differently is made again;
//! - the expert's demonstrations, when `from`'s sources.json records the same 'scenes', 'env'
//!   and 'expert' sections as `config` (the cloning's bc_epochs and bc_learning_rate aside) and
//!   `config` runs the expert.
//! Not the cloned policy, checkpoints or DAgger rounds: they depend on the network, --init and
//! the seed. Throws parkbench::Error naming `from` when it has no sources.json (not a
//! parkbench_train run folder) or is `run_dir` itself.
ReusedInputs reuse_run_inputs(const rl::TrainConfig& config, const std::filesystem::path& from,
                              const std::filesystem::path& run_dir);

}  // namespace parkbench::train
