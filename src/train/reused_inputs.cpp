// Another run folder's scenes and demonstrations, taken by a fresh run (parkbench_train --reuse).
#include "parkbench/train/reused_inputs.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <system_error>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/train/expert_phases.hpp"

namespace fs = std::filesystem;

namespace parkbench::train {
namespace {

void copy_atomically(const fs::path& from, const fs::path& to) {
  io::write_file_atomically(to, io::read_file(from));
}

//! The regular files in `dir` whose names start with `prefix` and end with `extension`.
std::vector<fs::path> files_in(const fs::path& dir, const std::string& prefix,
                               const std::string& extension) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file(ec) && name.rfind(prefix, 0) == 0 &&
        entry.path().extension() == extension)
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());  // the listing's order is the file system's
  return files;
}

}  // namespace

ReusedInputs reuse_run_inputs(const rl::TrainConfig& config, const fs::path& from,
                              const fs::path& run_dir) {
  const fs::path sources = from / "sources.json";
  std::error_code ec;
  if (!fs::is_regular_file(sources, ec))
    throw Error("--reuse '" + from.string() +
                "': no sources.json, so not a parkbench_train run folder (or one stopped before "
                "its scenes were made)");
  if (fs::equivalent(from, run_dir, ec))
    throw Error("--reuse '" + from.string() + "' is the run folder itself (--out)");
  ReusedInputs reused;
  const std::vector<fs::path> sets = files_in(from / "scenes", "set_", ".bin");
  if (!sets.empty()) fs::create_directories(run_dir / "scenes");
  for (const fs::path& set : sets) copy_atomically(set, run_dir / "scenes" / set.filename());
  reused.scene_sets = static_cast<int>(sets.size());

  if (!config.expert.enabled) {
    reused.why_not = "the config runs no expert";
    return reused;
  }
  // The demonstrations depend on the training scenes, the env and the expert's search settings
  // alone: the cloning's epochs and learning rate act after them.
  nlohmann::json recorded = io::read_config_json(sources);
  nlohmann::json wanted = run_sources(config);
  for (nlohmann::json* record : {&recorded, &wanted})
    if (record->contains("expert") && (*record)["expert"].is_object())
      for (const char* cloning : {"bc_epochs", "bc_learning_rate"})
        (*record)["expert"].erase(cloning);
  for (const char* section : {"scenes", "env", "expert"})
    if (!recorded.contains(section) || recorded[section] != wanted[section]) {
      reused.why_not = sources.string() + " records another '" + section + "' section";
      return reused;
    }
  const std::vector<fs::path> parts = files_in(from / "demos", "part_", ".json");
  const bool merged = fs::is_regular_file(from / "demonstrations.json", ec);
  if (parts.empty() && !merged) {
    reused.why_not = from.string() + " has no demonstrations yet";
    return reused;
  }
  if (!parts.empty()) fs::create_directories(run_dir / "demos");
  for (const fs::path& part : parts) copy_atomically(part, run_dir / "demos" / part.filename());
  // Last: the merged file marks the phase done (expert_phases.hpp).
  if (merged) copy_atomically(from / "demonstrations.json", run_dir / "demonstrations.json");
  reused.demonstrations = true;
  return reused;
}

}  // namespace parkbench::train
