// Expert demonstrations (cached in parts) and behaviour cloning before PPO.
#include "parkbench/train/expert_phases.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/rl/behaviour_cloning.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/train/demonstration_search.hpp"

namespace fs = std::filesystem;

namespace parkbench::train {
namespace {
void say(const LogFn& log, const std::string& line) {
  if (log) log(line);
}

fs::path part_file(const fs::path& run_dir, int part) {
  char name[32];
  std::snprintf(name, sizeof name, "part_%05d.json", part);
  return run_dir / "demos" / name;
}
}  // namespace

ExpertDemos expert_demonstrations(const WorldSet& worlds, const EnvConfig& env,
                                  const rl::ExpertConfig& expert, const fs::path& run_dir,
                                  const LogFn& log, const std::atomic<bool>* stop,
                                  const mpi::Communicator* comm) {
  expert.validate();
  if (comm && comm->size() == 1) comm = nullptr;
  const bool root = !comm || comm->is_root();
  // Rank 0's view of the files, on every rank (the others never read them).
  auto root_sees = [&](bool seen) {
    return comm ? mpi::broadcast_string(*comm, root && seen ? "1" : "0") == "1" : seen;
  };
  auto stop_asked = [&] {
    const bool asked = stop && stop->load();
    return comm ? mpi::any_rank(*comm, asked) : asked;
  };
  ExpertDemos result;
  const fs::path merged = run_dir / "demonstrations.json";
  if (root_sees(fs::exists(merged))) {
    if (root) {
      result.demos = rl::load_demonstrations(merged);
      say(log, "demonstrations: " + std::to_string(result.demos.size()) + " read from " +
                   merged.string());
    }
    result.complete = true;
    return result;
  }
  if (root) fs::create_directories(run_dir / "demos");
  const int n = static_cast<int>(worlds.size());
  const int per_part = expert.part_scenes;
  const int parts = (n + per_part - 1) / per_part;
  std::vector<rl::Demonstration> all;
  for (int part = 0; part < parts; ++part) {
    const fs::path file = part_file(run_dir, part);
    if (!root_sees(fs::exists(file))) {
      if (stop_asked()) return result;
      const int begin = part * per_part;
      const int end = std::min(n, begin + per_part);
      WorldSet subset(worlds.begin() + begin, worlds.begin() + end);
      DemonstrationConfig config;
      config.extra_per_scenario = expert.extra_per_scenario;
      config.start_share = expert.start_share;
      config.perturb_xy_m = expert.perturb_xy_m;
      config.perturb_heading_deg = expert.perturb_heading_deg;
      config.seed = expert.seed + static_cast<std::uint64_t>(part);
      config.threads = expert.threads;
      const DemonstrationSet set = generate_demonstrations(subset, env, config, {}, comm);
      if (!root) continue;
      int failed = 0;
      for (const DemonstrationFailure& f : set.failures) {
        if (!f.logged_start) continue;
        ++failed;
        ++result.failed_logged_starts;
        say(log, "demonstrations: no expert path from the logged start of " + f.scenario + ": " +
                     f.reason);
      }
      rl::save_demonstrations(set.demos, file);
      ++result.parts_searched;
      char line[200];
      std::snprintf(line, sizeof line,
                    "demonstrations: part %d/%d (scenes %d-%d): %zu demonstrations from %d "
                    "searches, %d logged starts unsolved, %.1f s of search",
                    part + 1, parts, begin, end - 1, set.demos.size(), set.searches, failed,
                    set.search_s);
      say(log, line);
    }
    if (!root) continue;
    // Always the file's version, so that a fresh and a resumed run see the same numbers.
    const std::vector<rl::Demonstration> demos = rl::load_demonstrations(file);
    all.insert(all.end(), demos.begin(), demos.end());
  }
  result.complete = true;
  if (!root) return result;
  rl::save_demonstrations(all, merged);
  result.demos = rl::load_demonstrations(merged);
  say(log,
      "demonstrations: " + std::to_string(result.demos.size()) + " written to " + merged.string());
  return result;
}

void behaviour_clone_phase(rl::Trainer& trainer, const std::vector<rl::Demonstration>& demos,
                           const WorldSet& worlds, int epochs, double learning_rate,
                           std::uint64_t seed, const fs::path& run_dir,
                           const std::string& config_json, const LogFn& log) {
  const rl::TrainConfig& config = trainer.config();
  std::vector<rl::ReplayFailure> failures;
  const rl::DemoSamples samples =
      rl::replay_demonstrations(demos, worlds, config.env, config.chunking, &failures);
  for (const rl::ReplayFailure& f : failures)
    say(log, "demonstration " + std::to_string(f.demo_index) + " (" +
                 demos[static_cast<std::size_t>(f.demo_index)].scenario + ") skipped: " + f.reason);
  rl::BehaviourCloningConfig bc;
  bc.epochs = epochs;
  bc.learning_rate = learning_rate;
  bc.seed = seed;
  say(log, "behaviour cloning on " + std::to_string(samples.size()) + " decisions from " +
               std::to_string(demos.size() - failures.size()) + " of " +
               std::to_string(demos.size()) + " demonstrations, " + std::to_string(epochs) +
               " epochs");
  std::string csv = "epoch,loss,action_loss,value_loss,head_accuracy,chunk_accuracy,elapsed_s\n";
  rl::behaviour_clone(trainer.network(), samples, bc, [&](const rl::BcEpochStats& e) {
    char row[256];
    std::snprintf(row, sizeof row, "%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.3f\n", e.epoch, e.terms.loss,
                  e.terms.action_loss, e.terms.value_loss, e.terms.head_accuracy,
                  e.terms.chunk_accuracy, e.elapsed_s);
    csv += row;
    io::write_file_atomically(run_dir / "bc.csv", csv);
    char line[256];
    std::snprintf(line, sizeof line,
                  "bc epoch %d/%d  loss %.4f  action %.4f  value %.4f  heads right %.3f  chunks "
                  "right %.3f  %.1f s",
                  e.epoch, epochs, e.terms.loss, e.terms.action_loss, e.terms.value_loss,
                  e.terms.head_accuracy, e.terms.chunk_accuracy, e.elapsed_s);
    say(log, line);
  });
  rl::save_checkpoint(run_dir / "bc_policy.pbck", trainer.export_policy(config_json));
  say(log, "cloned policy written to " + (run_dir / "bc_policy.pbck").string());
}

nlohmann::json run_sources(const rl::TrainConfig& config) {
  rl::SceneSources scenes = config.scenes;
  rl::SceneSources validation = config.validation.scenes;
  rl::ExpertConfig expert = config.expert;
  scenes.threads = validation.threads = expert.threads = 1;  // no result depends on them
  nlohmann::json record = {{"scenes", scenes},
                           {"validation_scenes", validation},
                           {"expert", expert},
                           {"env", config.env},
                           {"chunking", config.chunking}};
  // Only when used, so that the runs made before DAgger existed still resume.
  if (config.dagger.enabled()) {
    rl::DaggerConfig dagger = config.dagger;
    dagger.threads = 1;
    dagger.start_fraction = 0.0;  // where episodes start, not how a round is made or cached
    record["dagger"] = dagger;
  }
  return record;
}

void check_run_sources(const rl::TrainConfig& config, const fs::path& run_dir, bool write) {
  const nlohmann::json record = run_sources(config);
  const fs::path file = run_dir / "sources.json";
  if (!fs::exists(file)) {
    if (write) io::write_file_atomically(file, record.dump(2) + "\n");
    return;
  }
  const nlohmann::json old = parkbench::io::read_config_json(file);
  std::vector<std::string> keys;
  for (const auto& item : record.items()) keys.push_back(item.key());
  for (const auto& item : old.items())
    if (!record.contains(item.key())) keys.push_back(item.key());  // a section dropped since
  for (const std::string& key : keys)
    if (!old.contains(key) || !record.contains(key) || old[key] != record[key])
      throw Error(file.string() + ": the run was made with another '" + key +
                  "' section than the config has now; cached scenes, demonstrations and "
                  "checkpoints would not match (use a new --out, or restore the config)");
}

}  // namespace parkbench::train
