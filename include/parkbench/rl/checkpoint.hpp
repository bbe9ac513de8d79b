#pragma once
// Training checkpoints and exported policies: one versioned, self-describing binary file.
//
//   magic "PBCKPT\0\n" | u32 version | u32 section count |
//   sections: u32 name length, name, u64 payload length, payload |
//   u64 FNV-1a-64 of every byte before it
//
// Sections: "meta" (text, one "key value" line per field: kind, every EnvConfig,
// ActionChunkingConfig and NetworkConfig field, trainer counters, RNG and curriculum state),
// "network" (serialize_network bytes), "optimizer" (Adam::serialize bytes; absent in an exported
// policy), "curriculum_window" (the success window), "config_json" (the run's effective config as
// JSON, for people; may be empty), then any extra sections (Checkpoint::extra_sections). Everything
// is checked on load: a corrupt, truncated or mismatched file throws parkbench::Error naming the
// file and what is wrong.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/rl/network_config.hpp"

namespace parkbench::rl {

inline constexpr std::uint32_t kCheckpointVersion = 1;

//! The trainer's counters and RNG at a rollout boundary.
struct TrainerState {
  std::int64_t updates{0};    //!< PPO updates done
  std::int64_t env_steps{0};  //!< primitive env steps done
  std::int64_t episodes{0};   //!< finished episodes
  std::uint64_t rng[4]{};     //!< the trainer's xoshiro state (sampling, shuffling, env seeds)
  std::uint64_t seed{0};      //!< the run's seed (informative)
};

struct Checkpoint {
  EnvConfig env{};
  ActionChunkingConfig chunking{};
  NetworkConfig network_config{};  //!< filled on load from the network blob
  std::string network;             //!< serialize_network() bytes
  std::string optimizer;           //!< Adam::serialize() bytes; empty in an exported policy
  TrainerState trainer{};
  CurriculumState curriculum{};
  std::string config_json;  //!< effective TrainConfig as JSON (informative)
  //! Optional sections after the five above, by name ("auto_curriculum", "validation"), for
  //! state that only some runs have; written only when present, so a checkpoint without them
  //! has the same bytes as before they existed, and older files load with none.
  std::map<std::string, std::string> extra_sections{};
  bool is_policy() const { return optimizer.empty(); }
};

std::string serialize_checkpoint(const Checkpoint& checkpoint);
//! Throws parkbench::Error prefixed with `context` (the file name) on bad magic, unsupported
//! version, truncation, checksum mismatch, missing section or malformed meta field.
Checkpoint deserialize_checkpoint(std::string_view bytes, const std::string& context);

//! Atomic write (temp file + rename): a crash never leaves a half-written checkpoint.
void save_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint);
Checkpoint load_checkpoint(const std::filesystem::path& file);

//! RUN_DIR/checkpoints/update_NNNNNNNN.pbck for `updates`.
std::filesystem::path checkpoint_path(const std::filesystem::path& run_dir, std::int64_t updates);
//! The checkpoint with the most updates in RUN_DIR/checkpoints; throws parkbench::Error naming
//! the folder if there is none.
std::filesystem::path latest_checkpoint(const std::filesystem::path& run_dir);

//! Where a resume of RUN_DIR starts (resume_checkpoint()).
struct ResumePoint {
  std::filesystem::path file;
  std::int64_t updates{0};
  //! On a checkpoint boundary: the resumed run repeats the uninterrupted one bit for bit.
  bool exact{false};
  std::filesystem::path newer;  //!< the newest checkpoint when it is not `file`, else empty
};
//! The newest checkpoint of RUN_DIR whose update is a multiple of `checkpoint_every`. The
//! trainer re-seeds every env after such a checkpoint, so the run's state there is all in the
//! file. A stop between boundaries (a signal, --total-steps) writes a checkpoint too, but the
//! envs' episodes in flight are not in it: a run resumed from there would differ from the
//! uninterrupted one. The updates after the boundary are run again instead. The newest checkpoint
//! (exact = false) when none lies on a boundary or `checkpoint_every` <= 0. Throws
//! parkbench::Error naming the folder if there is no checkpoint.
ResumePoint resume_checkpoint(const std::filesystem::path& run_dir, int checkpoint_every);

//! Throws parkbench::Error naming the first field where `checkpoint` differs from the given
//! configuration ("<context>: env.vehicle.wheelbase = 3 in the checkpoint, 2.8 in the config").
//! The reward weights (env.reward.*) may differ, as the learning rate may: a resumed run can
//! reshape its reward. Returns those differences, one "field: old -> new" each, for the log.
std::vector<std::string> check_compatible(const Checkpoint& checkpoint, const EnvConfig& env,
                                          const ActionChunkingConfig& chunking,
                                          const NetworkConfig& network, const std::string& context);

}  // namespace parkbench::rl
