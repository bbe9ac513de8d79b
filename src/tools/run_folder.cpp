#include "run_folder.hpp"

#include <csignal>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::cli {

namespace fs = std::filesystem;

bool has_checkpoint(const fs::path& run_dir) {
  std::error_code ec;
  if (!fs::is_directory(run_dir / "checkpoints", ec)) return false;
  for (const auto& entry : fs::directory_iterator(run_dir / "checkpoints", ec))
    if (entry.path().filename().string().rfind("update_", 0) == 0 &&
        entry.path().extension() == ".pbck")
      return true;
  return false;
}

std::string run_file_in(const fs::path& dir) {
  std::error_code ec;
  if (has_checkpoint(dir)) return "checkpoints/update_*.pbck";
  for (const char* name : {"policy.pbck", "bc_policy.pbck", "summary.json", "demonstrations.json"})
    if (fs::exists(dir / name, ec)) return name;
  // The pipeline's work before PPO: generated scenes, the expert's parts, DAgger rounds.
  for (const char* folder : {"scenes", "demos", "dagger"})
    if (fs::is_directory(dir / folder, ec) && !fs::is_empty(dir / folder, ec))
      return std::string(folder) + "/";
  return "";
}

void prepare_run_folder(const std::string& out, bool resume) {
  if (const std::string found = run_file_in(out); !found.empty() && !resume)
    throw Error("--out '" + out + "' holds a run (" + found +
                "); pass --resume to continue it, or choose a new --out");
  cli::prepare_outputs({{"--out", out, true}});
}

void check_resumed_config(const fs::path& run_dir, const nlohmann::json& given) {
  const fs::path file = run_dir / "config.json";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return;  // a run stopped before its config: nothing to hold
  nlohmann::json recorded = io::parse_json(io::read_file(file, io::kMaxJsonBytes), file.string());
  nlohmann::json wanted = given;
  for (nlohmann::json* j : {&recorded, &wanted})
    if (j->contains("env") && (*j)["env"].is_object()) (*j)["env"].erase("reward");
  for (const char* key : {"seed", "num_envs", "network", "chunking", "env"}) {
    const nlohmann::json a = recorded.value(key, nlohmann::json()),
                         b = wanted.value(key, nlohmann::json());
    if (a != b)
      throw Error("--resume: " + file.string() + " has " + key + " = " + a.dump() +
                  ", the config given has " + b.dump() +
                  ": a resume continues the same run (only PPO, curriculum, reward and step "
                  "settings may change); choose a new --out for a new run");
  }
}

void write_run_config(const fs::path& run_dir, const nlohmann::json& config) {
  io::write_file_atomically(run_dir / "config.json", config.dump(2) + "\n");
}

namespace {
std::atomic<bool> g_stop{false};  // constant-initialised: safe to set from a signal handler
extern "C" void on_stop_signal(int) { g_stop.store(true); }
}  // namespace

std::atomic<bool>& stop_requested() { return g_stop; }

void stop_on_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

}  // namespace parkbench::cli
