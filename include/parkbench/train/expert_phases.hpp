#pragma once
// The phases parkbench_train runs before PPO when a TrainConfig's `expert` section is enabled
// (docs/generalist.md): expert demonstrations on every training scene, cached in the run folder
// so that an interrupted phase resumes where it stopped, and behaviour cloning on them. Each
// phase leaves a file that marks it done: demonstrations.json, bc_policy.pbck.
#include <atomic>
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "parkbench/env/parking_env.hpp"
#include "parkbench/mpi/communicator.hpp"
#include "parkbench/rl/demonstration.hpp"
#include "parkbench/rl/train_config.hpp"
#include "parkbench/rl/trainer.hpp"

namespace parkbench::train {

//! Receives one human-readable line (the library never logs by itself).
using LogFn = std::function<void(const std::string&)>;

struct ExpertDemos {
  std::vector<rl::Demonstration> demos;  //!< read back from demonstrations.json
  bool complete{false};                  //!< false: stopped between parts (`stop` was set)
  int parts_searched{0};  //!< parts searched in this call (the rest came from the cache)
  int failed_logged_starts{
      0};  //!< in the parts searched now: scenes the expert could not park from their logged start
};

//! Demonstrations of the primitive A* expert (train/demonstration_search.hpp) from every
//! world's logged start and expert.extra_per_scenario perturbed states. Worlds are searched in
//! parts of expert.part_scenes (part k: worlds [k p, (k + 1) p), perturbation seed
//! expert.seed + k), each written atomically to RUN_DIR/demos/part_NNNNN.json; once all exist
//! they are merged into RUN_DIR/demonstrations.json. A present part or merged file is read, not
//! searched again, so an interrupted phase resumes at its first missing part and gives the same
//! file as an uninterrupted one, for any thread count. `stop` (may be null) is checked between
//! parts.
//!
//! With `comm` of several ranks (collective; RUN_DIR on a shared file system; docs/cluster.md)
//! the ranks split each part's searches (generate_demonstrations) and rank 0 alone reads and
//! writes the files: the same files as one process; `demos` is filled on rank 0 only. The stop
//! is agreed between parts, so every rank returns the same `complete`.
ExpertDemos expert_demonstrations(const WorldSet& worlds, const EnvConfig& env,
                                  const rl::ExpertConfig& expert,
                                  const std::filesystem::path& run_dir, const LogFn& log = {},
                                  const std::atomic<bool>* stop = nullptr,
                                  const mpi::Communicator* comm = nullptr);

//! Behaviour cloning of trainer.network() on `demos` (rl/behaviour_cloning.hpp: `epochs`
//! epochs at `learning_rate`, shuffled from `seed`): writes RUN_DIR/bc.csv (one row per epoch)
//! and RUN_DIR/bc_policy.pbck (the cloned policy, atomically, last).
void behaviour_clone_phase(rl::Trainer& trainer, const std::vector<rl::Demonstration>& demos,
                           const WorldSet& worlds, int epochs, double learning_rate,
                           std::uint64_t seed, const std::filesystem::path& run_dir,
                           const std::string& config_json, const LogFn& log = {});

//! What a run folder is made from: the scene sources, the validation scenes, the expert
//! settings, the env and the chunking (and the DAgger rounds when used), as JSON, thread counts
//! left out (they change no result).
nlohmann::json run_sources(const rl::TrainConfig& config);

//! The run folder's record of run_sources(), RUN_DIR/sources.json. When it exists the config
//! must match it (else parkbench::Error naming the section that changed), so cached scenes,
//! demonstrations and checkpoints are never mixed with another config's; when it does not and
//! `write`, it is written (parkbench_train does so once the scenes are made, so a config that
//! fails there leaves no record).
void check_run_sources(const rl::TrainConfig& config, const std::filesystem::path& run_dir,
                       bool write = true);

}  // namespace parkbench::train
