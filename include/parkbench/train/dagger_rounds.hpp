#pragma once
// DAgger rounds during PPO (rl::DaggerConfig, docs/generalist.md): the policy of the moment plans
// from every training scene's logged start, and the expert searches from states of the rollouts
// that failed, where the policy still could have recovered. Each round is written atomically to
// RUN_DIR/dagger/round_UUUUUUUU.json and read back, not searched again, when a resumed run comes
// to the same update, so a resumed run aggregates the same demonstrations as an uninterrupted one.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "parkbench/env/parking_env.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/demonstration.hpp"
#include "parkbench/rl/train_config.hpp"
#include "parkbench/train/expert_phases.hpp"

namespace parkbench::train {

struct DaggerRound {
  std::int64_t update{0};
  std::vector<rl::Demonstration> demos;  //!< the expert's, in (scene, state) order
  bool read_back{false};                 //!< true: the round's file existed; nothing was run
  // Measured when the round ran (zero when read back):
  int failed_starts{0};    //!< training scenes whose greedy rollout did not park
  int searches{0};         //!< expert searches (after thinning to max_searches)
  int search_failures{0};  //!< of those, the ones the expert could not solve
  double search_s{0.0};    //!< summed search time over threads [s]
};

//! RUN_DIR/dagger/round_UUUUUUUU.json, the file of the round at `update`.
std::filesystem::path dagger_round_file(const std::filesystem::path& run_dir, std::int64_t update);

//! The round at `update`: read from its file when present, else run with `policy` (greedy, at
//! most config.max_episode_steps primitive steps per rollout) over `worlds` and written.
//! Failed scenes are taken in world order, thinned evenly when their searches would pass
//! config.max_searches. Deterministic for any config.threads.
DaggerRound dagger_round(const rl::Checkpoint& policy, const WorldSet& worlds, const EnvConfig& env,
                         const rl::DaggerConfig& config, std::int64_t update,
                         const std::filesystem::path& run_dir);

//! The rounds' files in RUN_DIR with an update <= `up_to_update`, in update order, read back:
//! what a run resumed at that update had aggregated.
std::vector<DaggerRound> dagger_rounds_until(const std::filesystem::path& run_dir,
                                             std::int64_t up_to_update);

//! Runs the round of every config.every_updates-th update (after the update, before its
//! checkpoint) with the trainer's policy over `worlds` under the trainer's env, and adds the
//! round's demonstrations to the trainer's cloning samples. `log` gets one line per round. One
//! process only (the round's rollouts and searches are not split over ranks).
class DaggerRounds : public rl::TrainCallback {
public:
  DaggerRounds(const WorldSet& worlds, const rl::DaggerConfig& config,
               std::filesystem::path run_dir, LogFn log = {});
  bool on_update(rl::Trainer& trainer, const rl::TrainProgress& progress) override;

private:
  const WorldSet& worlds_;
  rl::DaggerConfig config_;
  std::filesystem::path run_dir_;
  LogFn log_;
};

//! For a resumed run: adds the demonstrations of every round up to trainer.updates(), in order,
//! as the uninterrupted run had; returns the number of rounds.
int restore_dagger_rounds(rl::Trainer& trainer, const std::filesystem::path& run_dir,
                          const LogFn& log = {});

}  // namespace parkbench::train
