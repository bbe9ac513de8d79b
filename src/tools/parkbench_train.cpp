// parkbench_train: trains the RL planner with PPO, action chunking and the curriculum
// (paper appendix F, Algorithm 1). See docs/training.md.
//
//   parkbench_train --scenarios DIR --config FILE --out RUN_DIR [--resume] [--threads N]
//                   [--seed S] [--total-steps N] [--demos FILE [--bc-epochs N] [--bc-lr X]
//                   [--bc-only]] [--verbose]
//   parkbench_train --env cartpole|acrobot [--config FILE] --out RUN_DIR [--seed S]
//                   [--total-steps N] [--threads N]
//
// With --env, PPO trains on a classic-control task (classic/classic_trainer.hpp) with the RL
// Zoo's hyper-parameters (configs/<env>.json; the same values are built in and used when
// --config is left out) and writes RUN_DIR/config.json, progress.csv and summary.json
// (docs/ppo_check.md).
//
// With --demos (and not --resume), the network is first behaviour-cloned on the demonstrations
// (rl/behaviour_cloning.hpp): RUN_DIR/bc.csv has one row per epoch and RUN_DIR/bc_policy.pbck
// the cloned policy; PPO then fine-tunes it.
// Writes RUN_DIR/config.json (the full effective config), progress.csv (one row per update),
// learning_curve.svg (refreshed every few updates), checkpoints/update_N.pbck (atomic, every
// checkpoint_every updates and on SIGINT/SIGTERM) and policy.pbck (the exported policy).
//
// Under mpirun (a build with PARKBENCH_MPI), the ranks train data-parallel: num_envs counts the
// envs of all ranks together, every update is bit-identical to one process with all of them,
// and rank 0 alone writes RUN_DIR (docs/cluster.md).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "parkbench/classic_control/classic_config_json.hpp"
#include "parkbench/classic_control/classic_trainer.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/mpi/job.hpp"
#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/mpi/root_work.hpp"
#include "parkbench/render/line_plot.hpp"
#include "parkbench/rl/behaviour_cloning.hpp"
#include "parkbench/rl/callbacks.hpp"
#include "parkbench/rl/network_io.hpp"
#include "parkbench/rl/trainer.hpp"
#include "parkbench/train/dagger_rounds.hpp"
#include "parkbench/train/expert_phases.hpp"
#include "parkbench/train/scene_cache.hpp"
#include "parkbench/train/training_scenes.hpp"

namespace fs = std::filesystem;
using namespace parkbench;

namespace {

constexpr const char* kUsage =
    "usage: parkbench_train --config FILE --out RUN_DIR [--resume] [--threads N]\n"
    "         (a config with a 'scenes' section: the whole pipeline, docs/generalist.md)\n"
    "       parkbench_train --scenarios DIR --config FILE --out RUN_DIR [--resume]\n"
    "                       [--threads N] [--seed S] [--total-steps N] [--verbose]\n"
    "                       [--demos FILE [--bc-epochs N] [--bc-lr X] [--bc-only]]\n"
    "       parkbench_train --export CKPT --out POLICY.pbck\n"
    "       parkbench_train --env cartpole|acrobot [--config FILE] --out RUN_DIR\n"
    "                       [--seed S] [--total-steps N] [--threads N]\n";

//! The command line, parsed.
struct Flags {
  std::optional<std::string> scenarios, config, out, demos, export_checkpoint, init, env, set;
  std::optional<int> threads, bc_epochs;
  std::optional<long> total_steps;
  std::optional<std::uint64_t> seed;
  std::optional<double> bc_lr;
  bool resume{false}, verbose{false}, bc_only{false}, print_config{false};
};

void declare(CLI::App& app, Flags& f) {
  cli::add_scenarios(app, f.scenarios, "the scenarios to train on (not with a 'scenes' config)");
  cli::add_config(app, f.config,
                  "the training config (rl::TrainConfig as JSON); with --env the\n"
                  "classic-control config (default: configs/<env>.json's values)");
  cli::add_out(app, f.out, "RUN_DIR",
               "the run folder (config.json, progress.csv, checkpoints/, policy.pbck);\n"
               "with --export the policy file to write");
  app.add_flag("--resume", f.resume,
               "continue the run in RUN_DIR from its newest checkpoint on a boundary\n"
               "(docs/training.md, \"Exact resume\")");
  cli::add_threads(app, f.threads, "threads stepping the envs (default: the config's)");
  cli::add_seed(app, f.seed, "the run's seed (default: the config's)");
  // Bounds checked here, so that a bad value names the flag rather than the config field.
  app.add_option("--total-steps", f.total_steps, "env steps to train for (default: the config's)")
      ->type_name("N")
      ->transform(cli::Integer)
      ->check(cli::at_least(1));
  // --demos and --init: no ExistingFile check, since under MPI only rank 0 reads them (the other
  // ranks, maybe on other machines, get what they need from it).
  app.add_option("--demos", f.demos,
                 "behaviour-clone the network on parkbench_demos' output before PPO\n"
                 "(not with --resume); --bc-epochs (default 40), --bc-lr (1e-3);\n"
                 "--bc-only stops after cloning")
      ->type_name("FILE");
  app.add_option("--bc-epochs", f.bc_epochs, "behaviour-cloning epochs (default 40)")
      ->type_name("N")
      ->transform(cli::Integer)
      ->check(cli::at_least(1));
  app.add_option("--bc-lr", f.bc_lr, "behaviour-cloning learning rate (default 1e-3)")
      ->type_name("X")
      ->transform(cli::FiniteNumber)
      ->check(cli::Positive);
  app.add_flag("--bc-only", f.bc_only, "stop after the behaviour cloning");
  auto* init = app.add_option("--init", f.init,
                              "start a fresh run (or the cloning) from CKPT's network weights")
                   ->type_name("CKPT");
  cli::add_input_file(app, "--export", f.export_checkpoint,
                      "with --out POLICY.pbck: writes checkpoint CKPT as an exported policy\n"
                      "(no optimiser state)",
                      "CKPT");
  app.add_option("--env", f.env,
                 "PPO on a classic-control task with the RL Zoo's hyper-parameters\n"
                 "(configs/<env>.json); writes progress.csv and summary.json")
      ->type_name("cartpole|acrobot")
      ->check(CLI::IsMember(classic_control::env_names()).description(""));
  app.add_option("--set", f.set,
                 "override config keys, values in JSON (nested keys with '/', as the RL Zoo's\n"
                 "--hyperparams): --set ppo/learning_rate=1e-4,num_envs=4")
      ->type_name("K=V[,K=V..]");
  app.add_flag("--print-config", f.print_config,
               "print the effective config (--config, --set and the flags applied, defaults\n"
               "filled in) as JSON and exit; no run folder is touched");
  cli::add_verbose(app, f.verbose);
  init->excludes("--resume");
}

//! The progress line of one PPO update, and at debug level the time split that
//! docs/cluster.md's scaling model starts from.
void log_update(const rl::TrainProgress& p) {
  spdlog::info("{}", rl::format_progress(p));
  spdlog::debug(
      "update {}: collect {:.4f} s (rollout exchange {:.4f} s), learn {:.4f} s (shards "
      "{:.4f} s, shard exchange {:.4f} s)",
      p.update, p.collect_s, p.gather_s, p.learn_s, p.ppo.shard_s, p.ppo.exchange_s);
}

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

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

//! Behaviour cloning before PPO: replays the demonstrations, trains on them, writes bc.csv and
//! bc_policy.pbck.
void clone_demonstrations(rl::Trainer& trainer, const rl::TrainConfig& config,
                          const WorldSet& worlds, const std::string& demos_file,
                          const rl::BehaviourCloningConfig& bc, const fs::path& run_dir,
                          const std::string& config_json) {
  const std::vector<rl::Demonstration> demos = rl::load_demonstrations(demos_file);
  std::vector<rl::ReplayFailure> failures;
  const rl::DemoSamples samples =
      rl::replay_demonstrations(demos, worlds, config.env, config.chunking, &failures);
  for (const rl::ReplayFailure& f : failures)
    spdlog::warn("demonstration {} ({}) skipped: {}", f.demo_index,
                 demos[static_cast<std::size_t>(f.demo_index)].scenario, f.reason);
  spdlog::info("behaviour cloning on {} decisions from {} of {} demonstrations, {} epochs",
               samples.size(), demos.size() - failures.size(), demos.size(), bc.epochs);
  std::string csv = "epoch,loss,action_loss,value_loss,head_accuracy,chunk_accuracy,elapsed_s\n";
  rl::behaviour_clone(trainer.network(), samples, bc, [&](const rl::BcEpochStats& e) {
    spdlog::info(
        "bc epoch {}/{}  loss {:.4f}  action {:.4f}  value {:.4f}  heads right {:.3f}  "
        "chunks right {:.3f}  {:.1f} s  ETA {:.0f} s",
        e.epoch, bc.epochs, e.terms.loss, e.terms.action_loss, e.terms.value_loss,
        e.terms.head_accuracy, e.terms.chunk_accuracy, e.elapsed_s,
        e.elapsed_s / e.epoch * (bc.epochs - e.epoch));
    csv +=
        fmt::format("{},{},{},{},{},{},{}\n", e.epoch, e.terms.loss, e.terms.action_loss,
                    e.terms.value_loss, e.terms.head_accuracy, e.terms.chunk_accuracy, e.elapsed_s);
    io::write_file_atomically(run_dir / "bc.csv", csv);
  });
  rl::save_checkpoint(run_dir / "bc_policy.pbck", trainer.export_policy(config_json));
  spdlog::info("cloned policy written to {}", (run_dir / "bc_policy.pbck").string());
}

//! Whether RUN_DIR/checkpoints holds a checkpoint (the folder exists from the first start on).
bool has_checkpoint(const fs::path& run_dir) {
  std::error_code ec;
  if (!fs::is_directory(run_dir / "checkpoints", ec)) return false;
  for (const auto& entry : fs::directory_iterator(run_dir / "checkpoints", ec))
    if (entry.path().filename().string().rfind("update_", 0) == 0 &&
        entry.path().extension() == ".pbck")
      return true;
  return false;
}

//! What every rank must agree on before it trains: the effective config and the options that
//! change the run (not --out, which may name another path to the same folder on each machine,
//! nor the thread count).
std::string run_identity(const CLI::App& app, const rl::TrainConfig& config) {
  rl::TrainConfig compared = config;
  compared.num_threads = 1;  // threads per rank may differ by machine: they never change results
  std::string text = nlohmann::json(compared).dump();
  for (const char* option : {"scenarios", "demos", "init", "bc-epochs", "bc-lr"}) {
    const CLI::Option* o = app.get_option(std::string("--") + option);
    text += std::string("\n") + option + " " + (o->count() ? o->as<std::string>() : "-");
  }
  for (const char* flag : {"resume", "bc-only"})
    text += std::string("\n") + flag + " " + (app.count(std::string("--") + flag) ? "1" : "0");
  return text;
}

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
  rl::StopFlag stop(g_stop);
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

//! What a run leaves in RUN_DIR that a fresh start would mix with or overwrite (any mode): a
//! checkpoint, the pipeline's record of its scenes, a cloned or exported policy, a finished
//! classic run's summary. A start killed before its first checkpoint leaves none of them: it
//! is started again (it has nothing to resume).
std::string run_file_in(const fs::path& dir) {
  std::error_code ec;
  if (has_checkpoint(dir)) return "checkpoints/update_*.pbck";
  for (const char* name : {"sources.json", "policy.pbck", "bc_policy.pbck", "summary.json"})
    if (fs::exists(dir / name, ec)) return name;
  return "";
}

//! Before any work: a run folder that holds a run is refused without --resume (nothing in it
//! changes), and the folder is made.
void prepare_run_folder(const std::string& out, bool resume) {
  if (const std::string found = run_file_in(out); !found.empty() && !resume)
    throw Error("--out '" + out + "' holds a run (" + found +
                "); pass --resume to continue it, or choose a new --out");
  cli::prepare_outputs({{"--out", out, true}});
}

//! --resume continues the run of RUN_DIR: the settings that make it that run (the seed, the
//! envs, the network, the chunking, the env but for its reward) must be the ones given. PPO,
//! curriculum, reward and step settings may change (docs/training.md, "Exact resume").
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

//! The one-command pipeline (docs/generalist.md): a config with a `scenes` section.
//! Under MPI rank 0 runs the single-process phases (scenes, demonstrations, cloning) and writes
//! RUN_DIR; the other ranks then read the scenes and demonstrations from RUN_DIR (a shared file
//! system) and get the cloned weights from rank 0.
int pipeline_main(const CLI::App& app, const Flags& flags, rl::TrainConfig config,
                  const fs::path& run_dir, const mpi::Communicator& comm) {
  if (flags.scenarios)
    throw Error("the config has a 'scenes' section; --scenarios is not used with it");
  for (const char* option : {"demos", "init", "bc-epochs", "bc-lr"})
    if (app.count(std::string("--") + option))
      throw Error(std::string("--") + option +
                  " is not used with a 'scenes' config (its 'expert' "
                  "section runs the demonstrations and the cloning)");
  if (flags.bc_only) throw Error("--bc-only is not used with a 'scenes' config");
  if (config.expert.enabled && !config.demonstrations.empty())
    throw Error(
        "the config has both 'expert.enabled' and 'demonstrations'; the expert phase "
        "writes RUN_DIR/demonstrations.json itself");
  if (config.dagger.enabled() && comm.size() > 1)
    throw Error("the 'dagger' rounds run in one process; start the run without mpirun");
  if (config.validation.enabled() && config.validation.scenes.empty())
    throw Error("validation.every_updates > 0 needs validation.scenes (generated validation sets)");
  const bool resume = flags.resume;
  mpi::on_root(comm, [&] {
    const bool has_run = fs::exists(run_dir / "sources.json") || has_checkpoint(run_dir);
    if (has_run && !resume)
      throw Error(run_dir.string() +
                  " holds a run; pass --resume to continue it, or choose a new --out");
    fs::create_directories(run_dir);
    train::check_run_sources(config, run_dir, false);
  });
  auto log = [](const std::string& line) { spdlog::info("{}", line); };

  // Scenes, made in-process: deterministic, so every start trains on the same scenes.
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
      train::cached_set_maker(generate, run_dir / "scenes", &cached, generator_configs);
  train::SceneSet train;
  WorldSet worlds, validation_worlds;
  SceneGroups validation_groups;
  // Rank 0 first (it generates and caches the sets), then the others (they read its cache).
  auto make_scenes = [&] {
    train = train::make_scene_set(config.scenes, make_set);
    for (const std::string& line : train.summary) spdlog::info("training scenes: {}", line);
    worlds = make_worlds(train.scenes, config.env);
    if (config.validation.enabled()) {
      const train::SceneSet validation = train::make_scene_set(config.validation.scenes, make_set);
      for (const std::string& line : validation.summary)
        spdlog::info("validation scenes: {}", line);
      validation_worlds = make_worlds(validation.scenes, config.env);
      validation_groups = validation.groups;
    }
  };
  mpi::on_root(comm, [&] {
    make_scenes();
    if (cached > 0)
      spdlog::info("{} generated sets read from {}", cached, (run_dir / "scenes").string());
    train::check_run_sources(config, run_dir);  // the scenes exist: record what they came from
  });
  if (!comm.is_root()) make_scenes();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // Phase 1: expert demonstrations (cached in parts, resumable), the searches split over the
  // ranks, the files written by rank 0.
  if (config.expert.enabled) {
    const bool complete = train::expert_demonstrations(worlds, config.env, config.expert, run_dir,
                                                       log, &g_stop, &comm)
                              .complete;
    // Rank 0 has written demonstrations.json once it gets here: the others may then read it.
    if (mpi::broadcast_string(comm, complete ? "1" : "0") != "1") {
      spdlog::info("stopped by signal during the demonstrations; --resume continues them");
      return 0;
    }
    config.demonstrations = (run_dir / "demonstrations.json").string();
  }

  rl::Trainer trainer(config, worlds, train.groups, &comm);
  if (config.validation.enabled())
    trainer.set_validation_scenes(validation_worlds, validation_groups);
  rl::TrainConfig effective = config;
  effective.network = trainer.network_config();
  nlohmann::json j = effective;
  const std::string config_json = j.dump(2) + "\n";
  mpi::on_root(comm, [&] {
    if (resume) check_resumed_config(run_dir, j);
    io::write_file_atomically(run_dir / "config.json", config_json);
  });
  spdlog::info(
      "{} training scenes in {} groups, {} validation scenes, {} envs on {} threads{}, {} "
      "network parameters",
      worlds.size(), train.groups.groups.size(), validation_worlds.size(), config.num_envs,
      config.num_threads,
      comm.size() > 1 ? fmt::format(" per rank and {} ranks", comm.size()) : std::string(),
      trainer.network().num_parameters());

  bool resumed = false;
  const bool has_checkpoint_file =
      mpi::broadcast_string(comm, comm.is_root() && has_checkpoint(run_dir) ? "1" : "0") == "1";
  if (resume && has_checkpoint_file) {
    const fs::path from = restore_resume_point(comm, trainer, run_dir);
    spdlog::info("resumed from {} (update {}, {} env steps)", from.string(), trainer.updates(),
                 trainer.env_steps());
    resumed = true;
    if (config.dagger.enabled()) train::restore_dagger_rounds(trainer, run_dir, log);
  }
  if (!resumed) {
    // Phase 2: behaviour cloning on rank 0 (skipped when its policy exists: the cloned weights
    // are read), its weights then sent to every rank.
    mpi::on_root(comm, [&] {
      if (fs::exists(run_dir / "progress.csv")) fs::remove(run_dir / "progress.csv");
      if (config.expert.enabled && config.expert.bc_epochs > 0) {
        const fs::path bc_file = run_dir / "bc_policy.pbck";
        if (fs::exists(bc_file)) {
          rl::load_parameters(trainer.network(), rl::load_checkpoint(bc_file).network,
                              bc_file.string());
          spdlog::info("behaviour cloning done before: weights from {}", bc_file.string());
        } else {
          train::behaviour_clone_phase(trainer, rl::load_demonstrations(config.demonstrations),
                                       worlds, config.expert.bc_epochs,
                                       config.expert.bc_learning_rate, config.seed, run_dir,
                                       config_json, log);
        }
      }
    });
    share_root_weights(comm, trainer);
    if (comm.size() > 1 ? mpi::any_rank(comm, g_stop.load()) : g_stop.load()) return 0;
  }

  // Phase 3: PPO (with the cloning term and the curriculum the config names).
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
  train::DaggerRounds dagger(worlds, config.dagger, run_dir, log);
  std::vector<rl::TrainCallback*> root_callbacks{&log_progress, progress_csv.get(), &curve,
                                                 &group_events};
  if (config.dagger.enabled()) root_callbacks.push_back(&dagger);
  root_callbacks.push_back(checkpoints.get());
  const rl::TrainProgress last = train_on_ranks(
      comm, trainer, comm.is_root() ? root_callbacks : std::vector<rl::TrainCallback*>{});
  if (!comm.is_root()) return 0;
  spdlog::info(
      "{} after {} updates, {} env steps; last checkpoint {}; policy {}{}",
      g_stop.load() ? "stopped by signal" : "done", last.update, last.env_steps,
      checkpoints->last_saved().string(), (run_dir / "policy.pbck").string(),
      config.validation.enabled() && last.validation.best_update > 0
          ? fmt::format("; best validation {:.3f} at update {} ({})", last.validation.best_success,
                        last.validation.best_update, (run_dir / "best.pbck").string())
          : std::string());
  return 0;
}

std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }

//! --env: PPO on a classic-control task; config.json, progress.csv and summary.json in RUN_DIR.
int classic_main(const CLI::App& app, const Flags& flags, const std::string& env) {
  for (const char* parking_only :
       {"scenarios", "resume", "demos", "bc-only", "init", "export", "set"})
    if (app.count(std::string("--") + parking_only))
      throw Error(std::string("--") + parking_only + " does not apply to --env " + env);
  const auto& out = flags.out;
  if (!out && !flags.print_config) throw Error("--env " + env + " needs --out RUN_DIR");
  const auto& config_file = flags.config;
  classic_control::ClassicTrainConfig config =
      config_file ? classic_control::load_classic_config(*config_file, env)
                  : classic_control::ClassicTrainConfig::zoo(env);
  if (flags.seed) config.seed = *flags.seed;  // non-negative (cli::add_seed)
  if (flags.total_steps) config.total_env_steps = *flags.total_steps;
  if (flags.threads) config.num_threads = *flags.threads;
  config.validate();
  if (flags.print_config) {
    std::cout << nlohmann::json(config).dump(2) << '\n';
    return 0;
  }
  prepare_run_folder(*out, false);
  const fs::path run_dir = *out;
  nlohmann::json effective = config;
  io::write_file_atomically(run_dir / "config.json", effective.dump(2) + "\n");

  classic_control::ClassicTrainer trainer(config);
  spdlog::info("{} ({}): {} envs, {} env steps, seed {}, {} network parameters", env,
               classic_control::gym_id(env), config.num_envs, config.total_env_steps, config.seed,
               trainer.network().num_parameters());
  std::string csv =
      "update,env_steps,episodes,rollout_episodes,mean_return,mean_length,eval_mean_return,"
      "eval_std_return,learning_rate,clip_range,policy_loss,value_loss,entropy_loss,approx_kl,"
      "clip_fraction,explained_variance,elapsed_s\n";
  double wall_s = 0.0;
  const classic_control::ClassicEval final_eval =
      trainer.train([&](const classic_control::ClassicProgress& p) {
        const double nan = std::nan("");
        csv += fmt::format(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", p.update, p.env_steps,
            p.episodes, p.rollout_episodes, csv_number(p.mean_return), csv_number(p.mean_length),
            csv_number(p.evaluated ? p.eval.mean_return : nan),
            csv_number(p.evaluated ? p.eval.std_return : nan), p.ppo.learning_rate,
            p.ppo.clip_range, p.ppo.policy_loss, p.ppo.value_loss, p.ppo.entropy_loss,
            p.ppo.approx_kl, p.ppo.clip_fraction, p.ppo.explained_variance, p.elapsed_s);
        wall_s = p.elapsed_s;
        if (p.evaluated)
          spdlog::info("update {}  {} steps  train return {:.1f}  eval {:.1f} +- {:.1f}  {:.1f} s",
                       p.update, p.env_steps, p.mean_return, p.eval.mean_return, p.eval.std_return,
                       p.elapsed_s);
      });
  io::write_file_atomically(run_dir / "progress.csv", csv);
  const nlohmann::json summary{{"env", env},
                               {"gym_id", classic_control::gym_id(env)},
                               {"seed", config.seed},
                               {"steps", trainer.env_steps()},
                               {"eval_episodes", final_eval.episodes},
                               {"eval_mean_return", final_eval.mean_return},
                               {"eval_std_return", final_eval.std_return},
                               {"eval_mean_length", final_eval.mean_length},
                               {"wall_s", wall_s}};
  io::write_file_atomically(run_dir / "summary.json", summary.dump(2) + "\n");
  spdlog::info("{}: eval {:.2f} +- {:.2f} over {} episodes after {} steps, {:.1f} s; {}", env,
               final_eval.mean_return, final_eval.std_return, final_eval.episodes,
               trainer.env_steps(), wall_s, (run_dir / "summary.json").string());
  return 0;
}

//! --out (the run folder, or with --export the policy file) against every input flag.
void check_train_outputs(const Flags& flags) {
  if (!flags.out) return;
  std::vector<cli::PathFlag> inputs;
  if (flags.scenarios) inputs.push_back({"--scenarios", *flags.scenarios, true});
  for (const auto& [flag, file] : {std::pair{"--config", &flags.config},
                                   {"--demos", &flags.demos},
                                   {"--init", &flags.init},
                                   {"--export", &flags.export_checkpoint}})
    if (*file) inputs.push_back({flag, **file});
  cli::check_outputs({{"--out", *flags.out, !flags.export_checkpoint}}, inputs);
  if (flags.export_checkpoint) cli::prepare_outputs({{"--out", *flags.out}});
}

int train_main(int argc, char** argv) {
  CLI::App app;
  cli::init_app(app, kUsage);
  Flags flags;
  declare(app, flags);
  if (!cli::parse(app, argc, argv)) return 0;
  check_train_outputs(flags);
  const mpi::Communicator& comm = mpi::job();
  if (comm.size() > 1 && (flags.env || flags.export_checkpoint))
    throw mpi::CollectiveError("--env and --export run in one process; start them without mpirun");
  if (const auto& env = flags.env) {  // one of classic_control::env_names()
    cli::setup_logging(flags.verbose);
    return classic_main(app, flags, *env);
  }
  if (const auto& checkpoint = flags.export_checkpoint) {
    const auto& out = flags.out;
    if (!out) throw Error("--export CKPT needs --out POLICY.pbck");
    rl::Checkpoint c = rl::load_checkpoint(*checkpoint);
    c.optimizer.clear();
    rl::save_checkpoint(*out, c);
    std::cout << "wrote " << *out << " (policy of " << *checkpoint << ", update "
              << c.trainer.updates << ", " << c.trainer.env_steps << " env steps)\n";
    return 0;
  }
  cli::setup_logging(flags.verbose);
  const auto& scenarios_dir = flags.scenarios;
  const auto& out = flags.out;
  rl::TrainConfig config;
  if (flags.set) {
    nlohmann::json j =
        flags.config ? parkbench::io::read_config_json(*flags.config) : nlohmann::json::object();
    cli::apply_settings(j, *flags.set, "--set");
    try {
      parkbench::io::read_into(j, config);
    } catch (const Error& e) {
      throw Error((flags.config ? *flags.config + " with " : std::string()) + "--set '" +
                  *flags.set + "': " + e.message());
    }
  } else if (flags.config) {
    config = io::load_config<rl::TrainConfig>(*flags.config);
  }
  if (flags.threads) config.num_threads = *flags.threads;
  if (flags.seed) config.seed = *flags.seed;
  if (flags.total_steps) config.total_env_steps = *flags.total_steps;
  // Before validation too: a rank with another config must not fail (or pass) alone.
  mpi::require_same_run(comm, run_identity(app, config));
  config.validate();
  if (flags.print_config) {
    if (comm.is_root()) std::cout << nlohmann::json(config).dump(2) << '\n';
    return 0;
  }
  if (out) prepare_run_folder(*out, flags.resume);
  if (!config.scenes.empty()) {
    if (!out) throw Error("--out RUN_DIR is required");
    return pipeline_main(app, flags, config, *out, comm);
  }
  if (config.dagger.enabled())
    throw Error(
        "the config's 'dagger' section needs a 'scenes' config (the pipeline runs the rounds)");
  if (!scenarios_dir || !out) throw Error("--scenarios DIR and --out RUN_DIR are required");
  const fs::path run_dir = *out;

  const std::vector<Scenario> scenarios = load_scenario_dir(*scenarios_dir);
  if (scenarios.empty()) throw Error(*scenarios_dir + ": no scenario files");
  rl::Trainer trainer(config, make_worlds(scenarios, config.env), {}, &comm);
  rl::TrainConfig effective = config;
  effective.network = trainer.network_config();
  nlohmann::json j = effective;
  const std::string config_json = j.dump(2) + "\n";
  mpi::on_root(comm, [&] {
    if (flags.resume) check_resumed_config(run_dir, j);
    fs::create_directories(run_dir);
    io::write_file_atomically(run_dir / "config.json", config_json);
  });
  spdlog::info("{} scenarios, {} envs on {} threads{}, {} network parameters; config in {}",
               scenarios.size(), config.num_envs, config.num_threads,
               comm.size() > 1 ? fmt::format(" per rank and {} ranks", comm.size()) : std::string(),
               trainer.network().num_parameters(), (run_dir / "config.json").string());

  if (flags.resume) {
    const fs::path from = restore_resume_point(comm, trainer, run_dir);
    spdlog::info("resumed from {} (update {}, {} env steps, stage {})", from.string(),
                 trainer.updates(), trainer.env_steps(), trainer.curriculum().stage());
  } else {
    mpi::on_root(comm, [&] {
      if (fs::exists(run_dir / "progress.csv"))
        fs::remove(run_dir / "progress.csv");  // a fresh run starts a fresh log
    });
  }
  if (const auto& init = flags.init) {  // not with --resume (excluded by the parser)
    const std::string bytes = mpi::from_root(comm, [&] { return io::read_file(*init); });
    rl::load_parameters(trainer.network(), rl::deserialize_checkpoint(bytes, *init).network, *init);
    spdlog::info("network weights from {}", *init);
  }
  if (const auto& demos_file = flags.demos; demos_file && !flags.resume) {
    rl::BehaviourCloningConfig bc;
    bc.epochs = flags.bc_epochs.value_or(bc.epochs);
    bc.learning_rate = flags.bc_lr.value_or(bc.learning_rate);
    bc.seed = config.seed;
    mpi::on_root(comm, [&] {
      clone_demonstrations(trainer, config, make_worlds(scenarios, config.env), *demos_file, bc,
                           run_dir, config_json);
    });
    share_root_weights(comm, trainer);
    if (flags.bc_only) return 0;
  } else if (flags.bc_only) {
    throw Error("--bc-only needs --demos FILE (and no --resume)");
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::unique_ptr<rl::SaveCheckpoints> checkpoints;
  std::unique_ptr<rl::ProgressCsv> progress_csv;
  if (comm.is_root()) {
    checkpoints = std::make_unique<rl::SaveCheckpoints>(run_dir, config_json);
    progress_csv = std::make_unique<rl::ProgressCsv>(run_dir / "progress.csv");
  }
  rl::OnUpdate log_progress(log_update);
  LearningCurve curve(run_dir / "learning_curve.svg", 5);
  const rl::TrainProgress last = train_on_ranks(
      comm, trainer,
      comm.is_root() ? std::vector<rl::TrainCallback*>{&log_progress, progress_csv.get(), &curve,
                                                       checkpoints.get()}
                     : std::vector<rl::TrainCallback*>{});
  if (!comm.is_root()) return 0;
  spdlog::info("{} after {} updates, {} env steps; last checkpoint {}; policy {}",
               g_stop.load() ? "stopped by signal" : "done", last.update, last.env_steps,
               checkpoints->last_saved().string(), (run_dir / "policy.pbck").string());
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return cli::run_main(train_main, argc, argv); }
