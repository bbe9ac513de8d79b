// parkbench_demos: demonstrations for behaviour cloning, from the primitive A* expert
// (train/demonstration_search.hpp). See docs/training.md, "Demonstrations".
//
//   parkbench_demos [--scenarios DIR] [--config TRAIN.json] [--extra N] [--threads N]
//                   [--seed S] -o DEMOS.json
//   parkbench_demos --policy FILE [--recovery N] [--merge OLD.json] ... -o DEMOS.json
// The second form is DAgger-style aggregation: the policy plans from every logged start, and the
// expert searches from N states of each failed rollout.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/mpi/job.hpp"
#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/rl/train_config.hpp"
#include "parkbench/train/demonstration_search.hpp"

namespace fs = std::filesystem;
using namespace parkbench;

namespace {

constexpr const char* kUsage =
    "usage: parkbench_demos [--scenarios DIR] [--config TRAIN.json] [--extra N]\n"
    "                       [--threads N] [--seed S] -o DEMOS.json\n"
    "       parkbench_demos --policy FILE [--recovery N] [--merge OLD.json] ... -o DEMOS.json\n\n"
    "Searches the env's own primitive actions (A*, the expert) from every logged start\n"
    "and from N perturbed states per scenario (default 16), and writes the action\n"
    "sequences. --config: the training config whose env (vehicle, actions, tolerances)\n"
    "the demonstrations must follow.\n";

//! The most perturbed states per scenario --extra takes.
constexpr long kMaxExtra = 10000;

int demos_main(int argc, char** argv) {
  CLI::App app;
  cli::init_app(app, kUsage);
  std::optional<std::string> scenarios_dir, config_file, out, policy, merge;
  std::optional<int> extra, threads, recovery;
  std::optional<std::uint64_t> seed;
  bool verbose = false;
  cli::add_scenarios(app, scenarios_dir,
                     "scenario folder; default ../shared/parkbench/rear_in if present,\n"
                     "else scenarios/");
  cli::add_config(app, config_file,
                  "the training config whose env (vehicle, actions, tolerances) the\n"
                  "demonstrations must follow",
                  "TRAIN.json");
  // Bounded: each state is a search and a slot in the job list (2e9 of them: bad_alloc).
  app.add_option("--extra", extra,
                 "perturbed states searched per scenario, in [0, " + std::to_string(kMaxExtra) +
                     "] (default 16)")
      ->type_name("N")
      ->transform(cli::Integer)
      ->check(cli::in_range(0, kMaxExtra));
  cli::add_threads(app, threads, "searches in parallel (default 2)");
  cli::add_seed(app, seed, "seed of the perturbed states (default 1)");
  cli::add_out(app, out, "DEMOS.json", "the demonstrations to write")->required();
  cli::add_input_file(app, "--policy", policy,
                      "instead: plan every logged start with this policy and search from\n"
                      "N states (--recovery, default 3) of each failed rollout, spread\n"
                      "evenly before its end (DAgger-style aggregation)");
  app.add_option("--recovery", recovery,
                 "with --policy: states searched per failed rollout (default 3)")
      ->type_name("N")
      ->transform(cli::Integer)
      ->check(cli::Positive);
  cli::add_input_file(app, "--merge", merge, "write OLD's demonstrations first, then the new ones",
                      "OLD");
  cli::add_verbose(app, verbose);
  if (!cli::parse(app, argc, argv)) return 0;
  // Under mpirun the ranks split the scenarios; rank 0 writes the one file (docs/cluster.md).
  const mpi::Communicator& comm = mpi::job();
  mpi::require_same_run(comm, cli::command_line_text(argc, argv));
  cli::setup_logging(verbose);
  if (comm.size() > 1 && policy)
    throw mpi::CollectiveError("--policy runs in one process; start it without mpirun");
  const std::string dir = cli::scenario_folder(scenarios_dir);
  std::vector<cli::PathFlag> inputs{
      {scenarios_dir ? "--scenarios" : "--scenarios (default)", dir, true}};
  for (const auto& [flag, file] :
       {std::pair{"--config", &config_file}, {"--policy", &policy}, {"--merge", &merge}})
    if (*file) inputs.push_back({flag, **file});
  cli::check_outputs({{"-o/--out", *out}}, inputs);
  if (comm.is_root()) cli::prepare_outputs({{"-o/--out", *out}});
  rl::TrainConfig train;
  if (config_file) train = io::load_config<rl::TrainConfig>(*config_file);
  train::DemonstrationConfig config;
  config.extra_per_scenario = extra.value_or(config.extra_per_scenario);
  config.threads = threads.value_or(config.threads);
  config.seed = seed.value_or(1);
  config.validate();

  const std::vector<Scenario> scenarios = load_scenario_dir(dir);
  if (scenarios.empty()) throw Error(dir + ": no scenario files");
  const WorldSet worlds = make_worlds(scenarios, train.env);
  std::vector<rl::Demonstration> merged;
  if (merge) merged = rl::load_demonstrations(*merge);
  if (policy) {
    const int per_failure = recovery.value_or(3);  // >= 1
    RlPlanner planner(RlPlannerConfig{*policy, 1000});
    std::vector<int> world_index;
    std::vector<VehicleState> starts;
    int failed = 0;
    for (std::size_t w = 0; w < worlds.size(); ++w) {
      const PlanResult r = planner.plan(worlds[w]->scenario(), {});
      if (r.status == PlanStatus::Success || r.path.size() < 2) continue;
      ++failed;
      // States spread over the rollout before its end: where the policy still could recover.
      for (int k = 1; k <= per_failure; ++k) {
        const std::size_t i = (r.path.size() - 1) * static_cast<std::size_t>(k) /
                              static_cast<std::size_t>(per_failure + 1);
        const PathPoint& p = r.path[i];
        if (worlds[w]->checker().collides(p.pose)) continue;
        world_index.push_back(static_cast<int>(w));
        starts.push_back({p.pose, p.steer_rad});
      }
    }
    cli::Progress progress("recovery demonstrations", starts.size(), "searches");
    const train::DemonstrationSet set = train::demonstrations_from_states(
        worlds, train.env, config, world_index, starts,
        [&](int done, int) { progress.update(static_cast<std::size_t>(done)); });
    progress.finish();
    const std::size_t added = set.demos.size();
    merged.insert(merged.end(), set.demos.begin(), set.demos.end());
    rl::save_demonstrations(merged, *out);
    spdlog::info(
        "policy failed {}/{} logged starts; {} recovery demonstrations from {} searches "
        "({} failed) in {:.1f} s of search; {} demonstrations written to {}",
        failed, worlds.size(), added, set.searches, set.failures.size(), set.search_s,
        merged.size(), *out);
    return 0;
  }
  cli::Progress progress("demonstrations", scenarios.size() * (1 + config.extra_per_scenario),
                         "searches");
  const train::DemonstrationSet set = train::generate_demonstrations(
      worlds, train.env, config,
      [&](int done, int) {
        if (comm.is_root())  // rank 0's own searches, scaled to the whole job
          progress.update(static_cast<std::size_t>(done) * static_cast<std::size_t>(comm.size()));
      },
      &comm);
  if (!comm.is_root()) return 0;
  progress.finish();
  for (const train::DemonstrationFailure& f : set.failures)
    if (f.logged_start)
      spdlog::warn("no demonstration from the logged start of {}: {}", f.scenario, f.reason);
  int logged = 0;
  for (const train::DemonstrationFailure& f : set.failures) logged += f.logged_start ? 1 : 0;
  std::size_t steps = 0;
  for (const rl::Demonstration& d : set.demos) steps += d.actions.size();
  merged.insert(merged.end(), set.demos.begin(), set.demos.end());
  rl::save_demonstrations(merged, *out);
  spdlog::info(
      "{} demonstrations ({} primitive steps) from {} searches in {:.1f} s of search; "
      "logged starts solved {}/{}; written to {}",
      merged.size(), steps, set.searches, set.search_s, static_cast<int>(scenarios.size()) - logged,
      scenarios.size(), *out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return cli::run_main(demos_main, argc, argv); }
