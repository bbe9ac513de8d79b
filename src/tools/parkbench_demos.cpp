// parkbench_demos: demonstrations for behaviour cloning, from the primitive A* expert
// (learned/demonstration_search.hpp). See docs/training.md, "Demonstrations".
//
//   parkbench_demos [--scenarios DIR] [--config TRAIN.json] [--extra N] [--threads N]
//                   [--seed S] -o DEMOS.json
//   parkbench_demos --policy FILE [--recovery N] [--merge OLD.json] ... -o DEMOS.json
// The second form is DAgger-style aggregation: the policy plans from every logged start, and the
// expert searches from N states of each failed rollout.
#include <filesystem>
#include <iostream>

#include <spdlog/spdlog.h>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/config/config_json.hpp"
#include "parkbench/mpi/job.hpp"
#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/learned/demonstration_search.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/rl/train_config.hpp"
#include "parkbench/io/scenario_io.hpp"

namespace fs = std::filesystem;
using namespace parkbench;

namespace {

int demos_main(int argc, char** argv) {
  cli::Args args(argc, argv,
                 {"scenarios", "config", "extra", "threads", "seed", "out", "policy", "recovery",
                  "merge"},
                 {"verbose"});
  if (args.help()) {
    std::cout << "usage: parkbench_demos [--scenarios DIR] [--config TRAIN.json] [--extra N]\n"
                 "                       [--threads N] [--seed S] -o DEMOS.json\n\n"
                 "Searches the env's own primitive actions (A*, the expert) from every logged start\n"
                 "and from N perturbed states per scenario (default 16), and writes the action\n"
                 "sequences. --config: the training config whose env (vehicle, actions, tolerances)\n"
                 "the demonstrations must follow.\n\n"
                 "  --policy FILE   instead: plan every logged start with this policy and search from\n"
                 "                  N states (--recovery, default 3) of each failed rollout, spread\n"
                 "                  evenly before its end (DAgger-style aggregation)\n"
                 "  --merge OLD     write OLD's demonstrations first, then the new ones\n";
    return 0;
  }
  // Under mpirun the ranks split the scenarios; rank 0 writes the one file (docs/cluster.md).
  const mpi::Communicator& comm = mpi::job();
  {
    std::string command_line;
    for (int i = 1; i < argc; ++i) command_line += std::string(argv[i]) + '\n';
    mpi::require_same_run(comm, command_line);
  }
  cli::setup_logging(args.has("verbose"));
  if (comm.size() > 1 && args.has("policy"))
    throw mpi::CollectiveError("--policy runs in one process; start it without mpirun");
  const auto out = args.get("out");
  if (!out) throw Error("-o/--out DEMOS.json is required");
  const std::string dir = args.has("scenarios") ? *args.get("scenarios")
                                                : default_scenario_dir().string();
  rl::TrainConfig train;
  if (const auto file = args.get("config")) train = io::load_config<rl::TrainConfig>(*file);
  DemonstrationConfig config;
  config.extra_per_scenario = static_cast<int>(args.get_int("extra", config.extra_per_scenario));
  config.threads = static_cast<int>(args.get_int("threads", config.threads));
  config.seed = static_cast<std::uint64_t>(args.get_int("seed", 1));
  config.validate();

  const std::vector<Scenario> scenarios = load_scenario_dir(dir);
  if (scenarios.empty()) throw Error(dir + ": no scenario files");
  const WorldSet worlds = make_worlds(scenarios, train.env);
  std::vector<rl::Demonstration> merged;
  if (const auto old = args.get("merge")) merged = rl::load_demonstrations(*old);
  if (const auto policy = args.get("policy")) {
    const int per_failure = static_cast<int>(args.get_int("recovery", 3));
    if (per_failure < 1) throw Error("--recovery must be >= 1");
    RlPlanner planner(RlPlannerConfig {*policy, 1000});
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
    const DemonstrationSet set = demonstrations_from_states(
        worlds, train.env, config, world_index, starts,
        [&](int done, int) { progress.update(static_cast<std::size_t>(done)); });
    progress.finish();
    const std::size_t added = set.demos.size();
    merged.insert(merged.end(), set.demos.begin(), set.demos.end());
    rl::save_demonstrations(merged, *out);
    spdlog::info("policy failed {}/{} logged starts; {} recovery demonstrations from {} searches "
                 "({} failed) in {:.1f} s of search; {} demonstrations written to {}",
                 failed, worlds.size(), added, set.searches, set.failures.size(), set.search_s,
                 merged.size(), *out);
    return 0;
  }
  cli::Progress progress("demonstrations", scenarios.size() * (1 + config.extra_per_scenario),
                         "searches");
  const DemonstrationSet set = generate_demonstrations(
      worlds, train.env, config,
      [&](int done, int) {
        if (comm.is_root())  // rank 0's own searches, scaled to the whole job
          progress.update(static_cast<std::size_t>(done) * static_cast<std::size_t>(comm.size()));
      },
      &comm);
  if (!comm.is_root()) return 0;
  progress.finish();
  for (const DemonstrationFailure& f : set.failures)
    if (f.logged_start) spdlog::warn("no demonstration from the logged start of {}: {}", f.scenario, f.reason);
  int logged = 0;
  for (const DemonstrationFailure& f : set.failures) logged += f.logged_start ? 1 : 0;
  std::size_t steps = 0;
  for (const rl::Demonstration& d : set.demos) steps += d.actions.size();
  merged.insert(merged.end(), set.demos.begin(), set.demos.end());
  rl::save_demonstrations(merged, *out);
  spdlog::info("{} demonstrations ({} primitive steps) from {} searches in {:.1f} s of search; "
               "logged starts solved {}/{}; written to {}",
               merged.size(), steps, set.searches, set.search_s,
               static_cast<int>(scenarios.size()) - logged, scenarios.size(), *out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return cli::run_main(demos_main, argc, argv); }
