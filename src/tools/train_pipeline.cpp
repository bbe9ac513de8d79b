#include "train_pipeline.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/mpi/root_work.hpp"
#include "parkbench/render/line_plot.hpp"
#include "parkbench/rl/callbacks.hpp"
#include "parkbench/rl/network_io.hpp"
#include "parkbench/rl/trainer.hpp"
#include "parkbench/train/dagger_rounds.hpp"
#include "parkbench/train/expert_phases.hpp"
#include "parkbench/train/reused_inputs.hpp"
#include "parkbench/train/scene_cache.hpp"
#include "parkbench/train/training_scenes.hpp"
#include "run_folder.hpp"

namespace parkbench::cli {

namespace fs = std::filesystem;

namespace {

//! The progress line of one PPO update, and at debug level the time split that
//! docs/cluster.md's scaling model starts from.
void log_update(const rl::TrainProgress& p) {
  spdlog::info("{}", rl::format_progress(p));
  spdlog::debug(
      "update {}: collect {:.4f} s (rollout exchange {:.4f} s), learn {:.4f} s (shards "
      "{:.4f} s, shard exchange {:.4f} s)",
      p.update, p.collect_s, p.gather_s, p.learn_s, p.ppo.shard_s, p.ppo.exchange_s);
}

//! Learning curve: success rate and mean return against env steps, stage changes marked.
class LearningCurve : public rl::TrainCallback {
public:
  LearningCurve(fs::path file, int every) : file_(std::move(file)), every_(every) {}
  bool on_update(rl::Trainer&, const rl::TrainProgress& p) override {
    plot_.x.push_back(static_cast<double>(p.env_steps));
    success_.push_back(p.success_rate);
    returns_.push_back(p.rollout_episodes ? p.mean_return : std::nan(""));
    if (p.promoted)
      plot_.markers.push_back(
          {static_cast<double>(p.env_steps), "stage " + std::to_string(p.stage)});
    if (++count_ % every_ == 0) write();
    return false;
  }
  void on_train_end(rl::Trainer&, const rl::TrainProgress&) override { write(); }

private:
  void write() {
    if (plot_.x.empty()) return;
    plot_.title = "parkbench_train learning curve";
    plot_.x_label = "env steps";
    plot_.y_label = "success rate / mean return";
    plot_.series = {{"success rate", success_, "", false}, {"mean return", returns_, "", true}};
    io::write_file_atomically(file_, render::line_plot_svg(plot_));
  }
  fs::path file_;
  int every_, count_{0};
  render::LinePlot plot_;
  std::vector<double> success_, returns_;
};

//! Rank 0's network weights on every rank (after a phase that rank 0 ran alone).
void share_root_weights(const mpi::Communicator& comm, rl::Trainer& trainer) {
  if (comm.size() == 1) return;
  auto& p = trainer.network().parameters();
  std::vector<std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(p.data()),
                                  reinterpret_cast<const std::uint8_t*>(p.data() + p.size()));
  comm.broadcast(bytes);
  std::memcpy(p.data(), bytes.data(), bytes.size());
}

//! The checkpoint a resume starts from (rl::resume_checkpoint: the newest on a checkpoint
//! boundary), read by rank 0 and sent to all (the others need no access to the run folder).
//! Returns its path for the log.
fs::path restore_resume_point(const mpi::Communicator& comm, rl::Trainer& trainer,
                              const fs::path& run_dir) {
  fs::path latest;
  const std::string bytes = mpi::from_root(comm, [&] {
    const int every = trainer.config().checkpoint_every;
    const rl::ResumePoint point = rl::resume_checkpoint(run_dir, every);
    if (!point.newer.empty())
      spdlog::info(
          "{} was written by a stop between checkpoint boundaries (every {} updates), without "
          "the episodes in flight; resuming from the boundary at update {} instead, so that "
          "the run repeats the uninterrupted one bit for bit",
          point.newer.string(), every, point.updates);
    else if (!point.exact)
      spdlog::warn(
          "{} is not on a checkpoint boundary (every {} updates) and no earlier one is kept: "
          "the envs start fresh episodes here, so the resumed run continues this checkpoint "
          "but is not the uninterrupted run bit for bit",
          point.file.string(), every);
    latest = point.file;
    return io::read_file(latest);
  });
  const std::string name = mpi::broadcast_string(comm, latest.string());
  for (const std::string& change : trainer.restore(rl::deserialize_checkpoint(bytes, name), name))
    spdlog::warn("reward changed on resume: {}", change);
  return name;
}

//! The run's callbacks: all on rank 0; elsewhere only the stop flag (the stop is agreed).
rl::TrainProgress train_on_ranks(const mpi::Communicator& comm, rl::Trainer& trainer,
                                 std::vector<rl::TrainCallback*> root_callbacks) {
  rl::StopFlag stop(stop_requested());
  if (!comm.is_root()) root_callbacks.clear();
  root_callbacks.push_back(&stop);
  return trainer.train_with(root_callbacks);
}

//! Logs the automatic curriculum's changes.
class LogGroupEvents : public rl::TrainCallback {
public:
  void on_group_event(rl::Trainer&, const GroupEvent& e) override {
    spdlog::info("{}", e.message());
  }
  void on_promotion(rl::Trainer&, const PromotionEvent& e) override {
    spdlog::info("{}", e.message());
  }
};

void log_line(const std::string& line) { spdlog::info("{}", line); }

//! What --reuse took, and why it left the demonstrations behind.
void log_reused(const train::ReusedInputs& reused, const TrainPlan& plan) {
  spdlog::info("--reuse: {} generated scene sets copied from {}", reused.scene_sets,
               plan.reuse.string());
  if (reused.demonstrations)
    spdlog::info("--reuse: the expert's demonstrations copied from {}", plan.reuse.string());
  else
    spdlog::info("--reuse: the expert's demonstrations not taken ({}){}", reused.why_not,
                 plan.config.expert.enabled ? "; the expert searches them" : "");
}

//! The config's sections that contradict each other or the run.
void check_plan(const TrainPlan& plan, const mpi::Communicator& comm) {
  const rl::TrainConfig& config = plan.config;
  if (config.expert.enabled && !config.demonstrations.empty())
    throw Error(
        "the config has both 'expert.enabled' and 'demonstrations'; the expert phase "
        "writes RUN_DIR/demonstrations.json itself");
  if (config.dagger.enabled() && comm.size() > 1)
    throw Error("the 'dagger' rounds run in one process; start the run without mpirun");
  if (config.validation.enabled() && config.validation.scenes.empty())
    throw Error("validation.every_updates > 0 needs validation.scenes (generated validation sets)");
  if (plan.bc_only && (plan.resume || (plan.clone_demos.empty() && !config.expert.enabled)))
    throw Error(
        "--bc-only needs demonstrations to clone (--demos FILE, or an enabled 'expert' "
        "section) and no --resume");
  const fs::path& run_dir = plan.run_dir;
  mpi::on_root(comm, [&] {
    const bool has_run = !run_file_in(run_dir).empty();
    if (has_run && !plan.resume)
      throw Error(run_dir.string() +
                  " holds a run; pass --resume to continue it, or choose a new --out");
    if (plan.resume && !has_run)
      throw Error((run_dir / "checkpoints").string() +
                  ": no checkpoint (update_*.pbck) to resume from");
    fs::create_directories(run_dir);
    // A start killed before it made anything to resume left at most its record of the sources:
    // a fresh start replaces it.
    if (!plan.resume) fs::remove(run_dir / "sources.json");
    train::check_run_sources(config, run_dir, false);
  });
}

//! The training and validation scenes with their worlds and groups.
struct TrainingScenes {
  train::SceneSet train;
  WorldSet worlds, validation_worlds;
  SceneGroups validation_groups;
};

//! Scenes, made in-process: deterministic, so every start trains on the same scenes. Rank 0
//! first (it generates and caches the sets, and records their sources), then the others (they
//! read its cache).
TrainingScenes make_training_scenes(const TrainPlan& plan, const mpi::Communicator& comm) {
  const rl::TrainConfig& config = plan.config;
  int cached = 0;
  const auto generator_configs = std::make_shared<train::GeneratorConfigs>();
  const train::SetMaker generator = train::generator_set_maker(generator_configs);
  const train::SetMaker generate = [generator](const rl::GeneratedScenes& set,
                                               const rl::SceneSources& sources) {
    spdlog::info("generating {} {}/{} scenes, seed {} ...", set.n, set.family,
                 set.level.empty() ? "default" : set.level, set.seed);
    return generator(set, sources);
  };
  const train::SetMaker make_set =
      train::cached_set_maker(generate, plan.run_dir / "scenes", &cached, generator_configs);
  TrainingScenes out;
  auto make_scenes = [&] {
    out.train = train::make_scene_set(config.scenes, make_set);
    for (const std::string& line : out.train.summary) spdlog::info("training scenes: {}", line);
    out.worlds = make_worlds(out.train.scenes, config.env);
    if (config.validation.enabled()) {
      const train::SceneSet validation = train::make_scene_set(config.validation.scenes, make_set);
      for (const std::string& line : validation.summary)
        spdlog::info("validation scenes: {}", line);
      out.validation_worlds = make_worlds(validation.scenes, config.env);
      out.validation_groups = validation.groups;
    }
  };
  mpi::on_root(comm, [&] {
    make_scenes();
    if (cached > 0)
      spdlog::info("{} generated sets read from {}", cached, (plan.run_dir / "scenes").string());
    train::check_run_sources(config, plan.run_dir);  // the scenes exist: record their sources
  });
  if (!comm.is_root()) make_scenes();
  return out;
}

//! A fresh start's first weights: --init's, then the behaviour cloning on rank 0 (skipped when
//! its policy exists: the cloned weights are read), the weights then sent to every rank.
void first_weights(const TrainPlan& plan, rl::Trainer& trainer, const WorldSet& worlds,
                   const std::string& config_json, const mpi::Communicator& comm) {
  const rl::TrainConfig& config = plan.config;
  const fs::path& run_dir = plan.run_dir;
  mpi::on_root(comm, [&] {
    if (fs::exists(run_dir / "progress.csv"))
      fs::remove(run_dir / "progress.csv");  // a fresh run starts a fresh log
  });
  if (!plan.init.empty()) {
    const std::string bytes = mpi::from_root(comm, [&] { return io::read_file(plan.init); });
    rl::load_parameters(trainer.network(), rl::deserialize_checkpoint(bytes, plan.init).network,
                        plan.init);
    spdlog::info("network weights from {}", plan.init);
  }
  // --demos FILE, else the expert's demonstrations.
  const std::string& demos = plan.clone_demos.empty() ? config.demonstrations : plan.clone_demos;
  const bool clone = (!plan.clone_demos.empty() || config.expert.enabled) && !demos.empty() &&
                     config.expert.bc_epochs > 0;
  mpi::on_root(comm, [&] {
    if (!clone) return;
    const fs::path bc_file = run_dir / "bc_policy.pbck";
    if (fs::exists(bc_file)) {
      rl::load_parameters(trainer.network(), rl::load_checkpoint(bc_file).network,
                          bc_file.string());
      spdlog::info("behaviour cloning done before: weights from {}", bc_file.string());
    } else {
      train::behaviour_clone_phase(trainer, rl::load_demonstrations(demos), worlds,
                                   config.expert.bc_epochs, config.expert.bc_learning_rate,
                                   config.seed, run_dir, config_json, log_line);
    }
  });
  share_root_weights(comm, trainer);
}

//! PPO (with the cloning term and the curriculum the config names): progress.csv, the learning
//! curve, the DAgger rounds and the checkpoints, all written by rank 0.
int run_ppo(const TrainPlan& plan, rl::Trainer& trainer, const WorldSet& worlds,
            const std::string& config_json, const mpi::Communicator& comm) {
  const rl::TrainConfig& config = plan.config;
  const fs::path& run_dir = plan.run_dir;
  std::unique_ptr<rl::SaveCheckpoints> checkpoints;
  std::unique_ptr<rl::ProgressCsv> progress_csv;
  if (comm.is_root()) {
    checkpoints = std::make_unique<rl::SaveCheckpoints>(run_dir, config_json);
    progress_csv = std::make_unique<rl::ProgressCsv>(run_dir / "progress.csv", trainer);
  }
  rl::OnUpdate log_progress(log_update);
  LearningCurve curve(run_dir / "learning_curve.svg", 5);
  LogGroupEvents group_events;
  // Before the checkpoints: a round's demonstrations belong to the update it ran after.
  train::DaggerRounds dagger(worlds, config.dagger, run_dir, log_line);
  std::vector<rl::TrainCallback*> root_callbacks{&log_progress, progress_csv.get(), &curve,
                                                 &group_events};
  if (config.dagger.enabled()) root_callbacks.push_back(&dagger);
  root_callbacks.push_back(checkpoints.get());
  const rl::TrainProgress last = train_on_ranks(
      comm, trainer, comm.is_root() ? root_callbacks : std::vector<rl::TrainCallback*>{});
  if (!comm.is_root()) return 0;
  spdlog::info(
      "{} after {} updates, {} env steps; last checkpoint {}; policy {}{}",
      stop_requested().load() ? "stopped by signal" : "done", last.update, last.env_steps,
      checkpoints->last_saved().string(), (run_dir / "policy.pbck").string(),
      config.validation.enabled() && last.validation.best_update > 0
          ? fmt::format("; best validation {:.3f} at update {} ({})", last.validation.best_success,
                        last.validation.best_update, (run_dir / "best.pbck").string())
          : std::string());
  return 0;
}

}  // namespace

int train_pipeline(TrainPlan plan, const mpi::Communicator& comm) {
  rl::TrainConfig& config = plan.config;
  const fs::path& run_dir = plan.run_dir;
  check_plan(plan, comm);
  // Before the scenes: a fresh run takes another run's scene sets and demonstrations.
  if (!plan.reuse.empty())
    mpi::on_root(comm,
                 [&] { log_reused(train::reuse_run_inputs(config, plan.reuse, run_dir), plan); });
  const TrainingScenes scenes = make_training_scenes(plan, comm);
  stop_on_signals();
  // Phase 1: expert demonstrations (cached in parts, resumable), the searches split over the
  // ranks, the files written by rank 0.
  if (config.expert.enabled) {
    const bool complete = train::expert_demonstrations(scenes.worlds, config.env, config.expert,
                                                       run_dir, log_line, &stop_requested(), &comm)
                              .complete;
    // Rank 0 has written demonstrations.json once it gets here: the others may then read it.
    if (mpi::broadcast_string(comm, complete ? "1" : "0") != "1") {
      spdlog::info("stopped by signal during the demonstrations; --resume continues them");
      return 0;
    }
    config.demonstrations = (run_dir / "demonstrations.json").string();
  }

  rl::Trainer trainer(config, scenes.worlds, scenes.train.groups, &comm);
  if (config.validation.enabled())
    trainer.set_validation_scenes(scenes.validation_worlds, scenes.validation_groups);
  rl::TrainConfig effective = config;
  effective.network = trainer.network_config();
  const nlohmann::json effective_json = effective;
  const std::string config_json = effective_json.dump(2) + "\n";
  mpi::on_root(comm, [&] {
    if (plan.resume) check_resumed_config(run_dir, effective_json);
    write_run_config(run_dir, effective_json);
  });
  spdlog::info(
      "{} training scenes in {} groups, {} validation scenes, {} envs on {} threads{}, {} "
      "network parameters",
      scenes.worlds.size(), scenes.train.groups.groups.size(), scenes.validation_worlds.size(),
      config.num_envs, config.num_threads,
      comm.size() > 1 ? fmt::format(" per rank and {} ranks", comm.size()) : std::string(),
      trainer.network().num_parameters());

  if (const rl::DemonstrationUse& use = trainer.demonstration_use(); use.read > 0)
    spdlog::info(
        "demonstrations: {} read; {} free under the env's checker (margin {} m) give starts; {} "
        "replay to the goal, {} decisions for the cloning term",
        use.read, use.start_paths, config.env.collision.safety_margin_m, use.cloned,
        use.cloning_samples);

  const bool has_checkpoint_file =
      mpi::broadcast_string(comm, comm.is_root() && has_checkpoint(run_dir) ? "1" : "0") == "1";
  if (plan.resume && has_checkpoint_file) {
    const fs::path from = restore_resume_point(comm, trainer, run_dir);
    spdlog::info("resumed from {} (update {}, {} env steps)", from.string(), trainer.updates(),
                 trainer.env_steps());
    if (config.dagger.enabled()) train::restore_dagger_rounds(trainer, run_dir, log_line);
  } else {
    first_weights(plan, trainer, scenes.worlds, config_json, comm);
    if (plan.bc_only) {
      spdlog::info("--bc-only: stopped after the behaviour cloning ({})",
                   (run_dir / "bc_policy.pbck").string());
      return 0;
    }
    const bool stop = stop_requested().load();
    if (comm.size() > 1 ? mpi::any_rank(comm, stop) : stop) return 0;
  }
  return run_ppo(plan, trainer, scenes.worlds, config_json, comm);
}

}  // namespace parkbench::cli
