#pragma once
// The run folder of a training tool (parkbench_train, parkbench_ppo_check): a folder that holds
// a run is refused without --resume, a resume must continue the same run, the effective config
// goes to RUN_DIR/config.json, and SIGINT/SIGTERM ask the run to stop at the next update.
#include <atomic>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace parkbench::cli {

//! Whether RUN_DIR/checkpoints holds a checkpoint (update_*.pbck).
bool has_checkpoint(const std::filesystem::path& run_dir);

//! What a run leaves in RUN_DIR that a fresh start would mix with or overwrite (any tool): a
//! checkpoint, a cloned or exported policy, a finished PPO check's summary, the pipeline's
//! generated scenes, demonstrations or DAgger rounds; "" when none. A start killed before any of
//! them leaves nothing to resume: it is started again (its sources.json alone is replaced).
std::string run_file_in(const std::filesystem::path& dir);

//! Before any work: a run folder that holds a run is refused without `resume` (nothing in it
//! changes), and the folder is made; errors name --out.
void prepare_run_folder(const std::string& out, bool resume);

//! --resume continues the run of RUN_DIR: the settings that make it that run (the seed, the
//! envs, the network, the chunking, the env but for its reward) must be the ones given. PPO,
//! curriculum, reward and step settings may change (docs/training.md, "Exact resume").
void check_resumed_config(const std::filesystem::path& run_dir, const nlohmann::json& given);

//! Writes RUN_DIR/config.json (the effective config, 2-space JSON) atomically.
void write_run_config(const std::filesystem::path& run_dir, const nlohmann::json& config);

//! Set by SIGINT and SIGTERM once stop_on_signals() ran: the run stops after the update.
std::atomic<bool>& stop_requested();
void stop_on_signals();

}  // namespace parkbench::cli
