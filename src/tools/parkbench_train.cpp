// parkbench_train: trains the RL planner with PPO, action chunking and the curriculum
// (paper appendix F, Algorithm 1), in one pipeline (train_pipeline.hpp). See docs/training.md.
//
//   parkbench_train --config FILE --out RUN_DIR [--resume | --reuse RUN_DIR] [--threads N]
//                   [--seed S] [--total-steps N] [--set K=V,..] [--print-config] [--verbose]
//   parkbench_train --scenarios DIR --config FILE --out RUN_DIR [--init CKPT]
//                   [--demos FILE [--bc-only]] [...]
//   parkbench_train --export CKPT --out POLICY.pbck
//
// A config with a `scenes` section names its scenes (docs/generalist.md); --scenarios DIR is
// the same as a `scenes` section with the one folder DIR. With --demos (and not --resume), the
// network is first behaviour-cloned on the demonstrations for expert.bc_epochs epochs at
// expert.bc_learning_rate (rl/behaviour_cloning.hpp): RUN_DIR/bc.csv has one row per epoch and
// RUN_DIR/bc_policy.pbck the cloned policy; PPO then fine-tunes it.
// Writes RUN_DIR/config.json (the full effective config), sources.json (where the scenes came
// from), progress.csv (one row per update), learning_curve.svg (refreshed every few updates),
// checkpoints/update_N.pbck (atomic, every checkpoint_every updates and on SIGINT/SIGTERM) and
// policy.pbck (the exported policy).
//
// Under mpirun (a build with PARKBENCH_MPI), the ranks train data-parallel: num_envs counts the
// envs of all ranks together, every update is bit-identical to one process with all of them,
// and rank 0 alone writes RUN_DIR (docs/cluster.md).
//
// The classic-control PPO check is parkbench_ppo_check.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/mpi/job.hpp"
#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "run_folder.hpp"
#include "train_pipeline.hpp"

namespace fs = std::filesystem;
using namespace parkbench;
using namespace parkbench::cli;

namespace {

constexpr const char* kUsage =
    "usage: parkbench_train --config FILE --out RUN_DIR [--resume | --reuse RUN_DIR]\n"
    "                       [--threads N]\n"
    "         (a config with a 'scenes' section: the whole pipeline, docs/generalist.md)\n"
    "       parkbench_train --scenarios DIR --config FILE --out RUN_DIR [--resume]\n"
    "                       [--threads N] [--seed S] [--total-steps N] [--verbose]\n"
    "                       [--init CKPT] [--demos FILE [--bc-only]]\n"
    "       parkbench_train --export CKPT --out POLICY.pbck\n"
    "       (the classic-control PPO check: parkbench_ppo_check --env cartpole|acrobot)\n";

//! The command line, parsed.
struct Flags {
  std::optional<std::string> scenarios, config, out, demos, export_checkpoint, init, reuse;
  std::vector<std::string> set;  //!< every --set, applied in order
  std::optional<int> threads;
  std::optional<long> total_steps;
  std::optional<std::uint64_t> seed;
  bool resume{false}, verbose{false}, bc_only{false}, print_config{false};
  //! Flags that moved: given, they fail naming the replacement (moved_flag_error).
  std::optional<std::string> env, bc_epochs, bc_lr;
};

void declare(CLI::App& app, Flags& f) {
  add_scenarios(app, f.scenarios,
                "the scenarios to train on: a 'scenes' section with this one folder\n"
                "(not with a 'scenes' config)");
  add_config(app, f.config, "the training config (rl::TrainConfig as JSON)");
  add_out(app, f.out, "RUN_DIR",
          "the run folder (config.json, progress.csv, checkpoints/, policy.pbck);\n"
          "with --export the policy file to write");
  app.add_flag("--resume", f.resume,
               "continue the run in RUN_DIR from its newest checkpoint on a boundary\n"
               "(docs/training.md, \"Exact resume\")");
  auto* reuse = app.add_option("--reuse", f.reuse,
                               "a fresh run takes RUN_DIR's generated scenes, and its expert\n"
                               "demonstrations when made from the same scenes, env and expert\n"
                               "sections (docs/training.md, \"Reusing a run's inputs\")")
                    ->type_name("RUN_DIR");
  add_threads(app, f.threads, "threads stepping the envs (default: the config's)");
  add_seed(app, f.seed, "the run's seed (default: the config's)");
  // Bounds checked here, so that a bad value names the flag rather than the config field.
  app.add_option("--total-steps", f.total_steps, "env steps to train for (default: the config's)")
      ->type_name("N")
      ->transform(Integer)
      ->check(at_least(1));
  // --demos and --init: no ExistingFile check, since under MPI only rank 0 reads them (the other
  // ranks, maybe on other machines, get what they need from it).
  app.add_option("--demos", f.demos,
                 "behaviour-clone the network on parkbench_demos' output before PPO\n"
                 "(not with --resume) for the config's expert.bc_epochs (default 40) at\n"
                 "expert.bc_learning_rate (1e-3); --bc-only stops after cloning")
      ->type_name("FILE");
  app.add_flag("--bc-only", f.bc_only, "stop after the behaviour cloning");
  auto* init = app.add_option("--init", f.init,
                              "start a fresh run (or the cloning) from CKPT's network weights")
                   ->type_name("CKPT");
  add_input_file(app, "--export", f.export_checkpoint,
                 "with --out POLICY.pbck: writes checkpoint CKPT as an exported policy\n"
                 "(no optimiser state)",
                 "CKPT");
  add_settings(app, f.set,
               "override config keys, values in JSON (nested keys with '/', as the RL Zoo's\n"
               "--hyperparams): --set ppo/learning_rate=1e-4,num_envs=4");
  app.add_flag("--print-config", f.print_config,
               "print the effective config (--config, --set and the flags applied, defaults\n"
               "filled in) as JSON and exit; no run folder is touched");
  add_verbose(app, f.verbose);
  init->excludes("--resume");
  reuse->excludes("--resume");
  // Moved flags, left out of --help (an empty group hides them).
  app.add_option("--env", f.env, "")->group("");
  app.add_option("--bc-epochs", f.bc_epochs, "")->group("");
  app.add_option("--bc-lr", f.bc_lr, "")->group("");
}

//! A flag that moved fails with where it went.
void check_moved_flags(const Flags& f) {
  if (f.env)
    throw Error("--env: the classic-control PPO check is its own tool: parkbench_ppo_check --env " +
                *f.env + " --out RUN_DIR (docs/ppo_check.md)");
  if (f.bc_epochs)
    throw Error("--bc-epochs: the cloning's epochs are the config's expert.bc_epochs: --set " +
                std::string("expert/bc_epochs=") + *f.bc_epochs);
  if (f.bc_lr)
    throw Error(
        "--bc-lr: the cloning's learning rate is the config's expert.bc_learning_rate: --set " +
        std::string("expert/bc_learning_rate=") + *f.bc_lr);
}

//! What every rank must agree on before it trains: the effective config and the options that
//! change the run (not --out, which may name another path to the same folder on each machine,
//! nor the thread count).
std::string run_identity(const CLI::App& app, const rl::TrainConfig& config) {
  rl::TrainConfig compared = config;
  compared.num_threads = 1;  // threads per rank may differ by machine: they never change results
  std::string text = nlohmann::json(compared).dump();
  for (const char* option : {"scenarios", "demos", "init", "reuse"}) {
    const CLI::Option* o = app.get_option(std::string("--") + option);
    text += std::string("\n") + option + " " + (o->count() ? o->as<std::string>() : "-");
  }
  for (const char* flag : {"resume", "bc-only"})
    text += std::string("\n") + flag + " " + (app.count(std::string("--") + flag) ? "1" : "0");
  return text;
}

//! --out (the run folder, or with --export the policy file) against every input flag.
void check_train_outputs(const Flags& flags) {
  if (!flags.out) return;
  std::vector<PathFlag> inputs;
  if (flags.scenarios) inputs.push_back({"--scenarios", *flags.scenarios, true});
  if (flags.reuse) inputs.push_back({"--reuse", *flags.reuse, true});
  for (const auto& [flag, file] : {std::pair{"--config", &flags.config},
                                   {"--demos", &flags.demos},
                                   {"--init", &flags.init},
                                   {"--export", &flags.export_checkpoint}})
    if (*file) inputs.push_back({flag, **file});
  check_outputs({{"--out", *flags.out, !flags.export_checkpoint}}, inputs);
  if (flags.export_checkpoint) prepare_outputs({{"--out", *flags.out}});
}

//! --export CKPT --out POLICY.pbck: the checkpoint without its optimiser state.
int export_policy(const Flags& flags) {
  const auto& out = flags.out;
  if (!out) throw Error("--export CKPT needs --out POLICY.pbck");
  rl::Checkpoint c = rl::load_checkpoint(*flags.export_checkpoint);
  c.optimizer.clear();
  rl::save_checkpoint(*out, c);
  std::cout << "wrote " << *out << " (policy of " << *flags.export_checkpoint << ", update "
            << c.trainer.updates << ", " << c.trainer.env_steps << " env steps)\n";
  return 0;
}

//! The training config: --config's with --set applied, then --threads, --seed, --total-steps,
//! and --scenarios DIR as the `scenes` section's one folder.
rl::TrainConfig train_config(const Flags& flags) {
  rl::TrainConfig config;
  if (!flags.set.empty()) {
    nlohmann::json j =
        flags.config ? parkbench::io::read_config_json(*flags.config) : nlohmann::json::object();
    std::string given;  // the settings as typed, for the error message
    for (const std::string& settings : flags.set) {
      apply_settings(j, settings, "--set");
      given += (given.empty() ? "--set '" : " --set '") + settings + "'";
    }
    try {
      parkbench::io::read_into(j, config);
    } catch (const Error& e) {
      throw Error((flags.config ? *flags.config + " with " : std::string()) + given + ": " +
                  e.message());
    }
  } else if (flags.config) {
    config = io::load_config<rl::TrainConfig>(*flags.config);
  }
  if (flags.threads) config.num_threads = *flags.threads;
  if (flags.seed) config.seed = *flags.seed;
  if (flags.total_steps) config.total_env_steps = *flags.total_steps;
  if (flags.scenarios) {
    if (!config.scenes.empty())
      throw Error("the config has a 'scenes' section; --scenarios is not used with it");
    config.scenes.folders = {*flags.scenarios};
  }
  return config;
}

int train_main(int argc, char** argv) {
  CLI::App app;
  init_app(app, kUsage);
  Flags flags;
  declare(app, flags);
  if (!parse(app, argc, argv)) return 0;
  check_moved_flags(flags);
  check_train_outputs(flags);
  const mpi::Communicator& comm = mpi::job();
  if (comm.size() > 1 && flags.export_checkpoint)
    throw mpi::CollectiveError("--export runs in one process; start it without mpirun");
  if (flags.export_checkpoint) return export_policy(flags);
  setup_logging(flags.verbose);
  TrainPlan plan;
  plan.config = train_config(flags);
  // Before validation too: a rank with another config must not fail (or pass) alone.
  mpi::require_same_run(comm, run_identity(app, plan.config));
  plan.config.validate();
  if (flags.print_config) {
    if (comm.is_root()) std::cout << nlohmann::json(plan.config).dump(2) << '\n';
    return 0;
  }
  if (plan.config.scenes.empty())
    throw Error(
        "no scenes to train on: give --scenarios DIR, or a config with a 'scenes' section "
        "(docs/generalist.md)");
  if (flags.out) prepare_run_folder(*flags.out, flags.resume);
  if (!flags.out) throw Error("--out RUN_DIR is required");
  if (flags.demos && plan.config.expert.enabled)
    throw Error(
        "--demos is not used with an enabled 'expert' section (the expert phase makes the "
        "demonstrations and the cloning runs on them)");
  plan.run_dir = *flags.out;
  plan.clone_demos = flags.demos.value_or("");
  plan.init = flags.init.value_or("");
  plan.reuse = flags.reuse.value_or("");
  plan.resume = flags.resume;
  plan.bc_only = flags.bc_only;
  return train_pipeline(std::move(plan), comm);
}

}  // namespace

int main(int argc, char** argv) { return run_main(train_main, argc, argv); }
