#pragma once
// parkbench_train's one pipeline (docs/generalist.md): the scenes of the config's `scenes`
// section (generated sets and scenario folders; --scenarios DIR is one folder), the expert's
// demonstrations, behaviour cloning, then PPO with the cloning term, the curriculum and the
// DAgger rounds the config names, into one run folder that --resume continues bit for bit.
//
// Under MPI rank 0 runs the single-process phases (scenes, demonstrations, cloning) and writes
// RUN_DIR; the other ranks then read the scenes and demonstrations from RUN_DIR (a shared file
// system) and get the cloned weights from rank 0.
#include <filesystem>
#include <string>

#include "parkbench/mpi/communicator.hpp"
#include "parkbench/rl/train_config.hpp"

namespace parkbench::cli {

//! One training run, as parkbench_train's command line describes it.
struct TrainPlan {
  rl::TrainConfig config;         //!< validated, with a non-empty `scenes` section
  std::filesystem::path run_dir;  //!< --out
  std::string clone_demos{};      //!< --demos FILE: cloned on before PPO (else the expert's)
  std::string init{};             //!< --init CKPT: the first network weights ("" = fresh)
  std::filesystem::path reuse{};  //!< --reuse RUN_DIR: scenes and demonstrations taken from it
  bool resume{false};             //!< --resume
  bool bc_only{false};            //!< --bc-only: stop after the behaviour cloning
};

//! Runs the plan; returns the exit code (0 also when stopped by a signal: --resume continues).
int train_pipeline(TrainPlan plan, const mpi::Communicator& comm);

}  // namespace parkbench::cli
