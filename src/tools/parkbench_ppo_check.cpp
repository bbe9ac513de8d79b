// parkbench_ppo_check: our PPO on a classic-control task (classic/classic_trainer.hpp) with the
// RL Zoo's hyper-parameters, the check that it reaches the Zoo's results (docs/ppo_check.md).
//
//   parkbench_ppo_check --env cartpole|acrobot --out RUN_DIR [--config FILE] [--seed S]
//                       [--total-steps N] [--threads N] [--print-config] [--verbose]
//
// The hyper-parameters are configs/<env>.json's (the same values are built in and used when
// --config is left out). Writes RUN_DIR/config.json, progress.csv (one row per update) and
// summary.json (the final greedy evaluation).
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_common.hpp"
#include "parkbench/classic_control/classic_config_json.hpp"
#include "parkbench/classic_control/classic_trainer.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/mpi/job.hpp"
#include "run_folder.hpp"

namespace fs = std::filesystem;
using namespace parkbench;
using namespace parkbench::cli;

namespace {

constexpr const char* kUsage =
    "usage: parkbench_ppo_check --env cartpole|acrobot --out RUN_DIR [--config FILE]\n"
    "                           [--seed S] [--total-steps N] [--threads N] [--print-config]\n"
    "\n"
    "PPO on a classic-control task with the RL Zoo's hyper-parameters (docs/ppo_check.md);\n"
    "writes RUN_DIR/config.json, progress.csv and summary.json.\n";

//! The command line, parsed.
struct Flags {
  std::string env;
  std::optional<std::string> config, out;
  std::optional<int> threads;
  std::optional<long> total_steps;
  std::optional<std::uint64_t> seed;
  bool verbose{false}, print_config{false};
};

void declare(CLI::App& app, Flags& f) {
  app.add_option("--env", f.env, "the task: CartPole-v1 or Acrobot-v1")
      ->type_name("cartpole|acrobot")
      ->required()
      ->check(CLI::IsMember(classic_control::env_names()).description(""));
  add_config(app, f.config, "the classic-control config (default: configs/<env>.json's values)");
  add_out(app, f.out, "RUN_DIR", "the run folder (config.json, progress.csv, summary.json)");
  add_threads(app, f.threads, "threads stepping the envs (default: the config's)");
  add_seed(app, f.seed, "the run's seed (default: the config's)");
  app.add_option("--total-steps", f.total_steps, "env steps to train for (default: the config's)")
      ->type_name("N")
      ->transform(Integer)
      ->check(at_least(1));
  app.add_flag("--print-config", f.print_config,
               "print the effective config (--config and the flags applied, defaults filled\n"
               "in) as JSON and exit; no run folder is touched");
  add_verbose(app, f.verbose);
}

std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }

//! progress.csv's header and one row per update.
constexpr const char* kProgressHeader =
    "update,env_steps,episodes,rollout_episodes,mean_return,mean_length,eval_mean_return,"
    "eval_std_return,learning_rate,clip_range,policy_loss,value_loss,entropy_loss,approx_kl,"
    "clip_fraction,explained_variance,elapsed_s\n";
std::string progress_row(const classic_control::ClassicProgress& p) {
  const double nan = std::nan("");
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", p.update, p.env_steps,
                     p.episodes, p.rollout_episodes, csv_number(p.mean_return),
                     csv_number(p.mean_length), csv_number(p.evaluated ? p.eval.mean_return : nan),
                     csv_number(p.evaluated ? p.eval.std_return : nan), p.ppo.learning_rate,
                     p.ppo.clip_range, p.ppo.policy_loss, p.ppo.value_loss, p.ppo.entropy_loss,
                     p.ppo.approx_kl, p.ppo.clip_fraction, p.ppo.explained_variance, p.elapsed_s);
}

//! The run: config.json, then PPO with a progress.csv row per update, then summary.json.
int train(const std::string& env, const classic_control::ClassicTrainConfig& config,
          const fs::path& run_dir) {
  write_run_config(run_dir, nlohmann::json(config));
  classic_control::ClassicTrainer trainer(config);
  spdlog::info("{} ({}): {} envs, {} env steps, seed {}, {} network parameters", env,
               classic_control::gym_id(env), config.num_envs, config.total_env_steps, config.seed,
               trainer.network().num_parameters());
  std::string csv = kProgressHeader;
  double wall_s = 0.0;
  const classic_control::ClassicEval final_eval =
      trainer.train([&](const classic_control::ClassicProgress& p) {
        csv += progress_row(p);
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

int ppo_check_main(int argc, char** argv) {
  CLI::App app;
  init_app(app, kUsage);
  Flags flags;
  declare(app, flags);
  if (!parse(app, argc, argv)) return 0;
  if (flags.out && flags.config)
    check_outputs({{"--out", *flags.out, true}}, {{"--config", *flags.config}});
  if (mpi::job().size() > 1)
    throw mpi::CollectiveError("parkbench_ppo_check runs in one process; start it without mpirun");
  setup_logging(flags.verbose);
  const std::string& env = flags.env;  // one of classic_control::env_names()
  if (!flags.out && !flags.print_config) throw Error("--env " + env + " needs --out RUN_DIR");
  classic_control::ClassicTrainConfig config =
      flags.config ? classic_control::load_classic_config(*flags.config, env)
                   : classic_control::ClassicTrainConfig::zoo(env);
  if (flags.seed) config.seed = *flags.seed;  // non-negative (cli::add_seed)
  if (flags.total_steps) config.total_env_steps = *flags.total_steps;
  if (flags.threads) config.num_threads = *flags.threads;
  config.validate();
  if (flags.print_config) {
    std::cout << nlohmann::json(config).dump(2) << '\n';
    return 0;
  }
  prepare_run_folder(*flags.out, false);
  return train(env, config, *flags.out);
}

}  // namespace

int main(int argc, char** argv) { return run_main(ppo_check_main, argc, argv); }
