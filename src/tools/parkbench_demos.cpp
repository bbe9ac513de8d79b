// parkbench_demos: demonstrations for behaviour cloning, from the primitive A* expert
// (planners/demonstration_search.hpp). See docs/training.md, "Demonstrations".
//
//   parkbench_demos [--scenarios DIR] [--config TRAIN.json] [--extra N] [--threads N]
//                   [--seed S] -o DEMOS.json
#include <filesystem>
#include <iostream>

#include <spdlog/spdlog.h>

#include "cli_common.hpp"
#include "parkbench/error.hpp"
#include "parkbench/io/config_json.hpp"
#include "parkbench/planners/demonstration_search.hpp"
#include "parkbench/rl/train_config.hpp"
#include "parkbench/scenario_io.hpp"

namespace fs = std::filesystem;
using namespace parkbench;

namespace {

int demos_main(int argc, char** argv) {
  cli::Args args(argc, argv, {"scenarios", "config", "extra", "threads", "seed", "out"}, {"verbose"});
  if (args.help()) {
    std::cout << "usage: parkbench_demos [--scenarios DIR] [--config TRAIN.json] [--extra N]\n"
                 "                       [--threads N] [--seed S] -o DEMOS.json\n\n"
                 "Searches the env's own primitive actions (A*, the expert) from every logged start\n"
                 "and from N perturbed states per scenario (default 16), and writes the action\n"
                 "sequences. --config: the training config whose env (vehicle, actions, tolerances)\n"
                 "the demonstrations must follow.\n";
    return 0;
  }
  cli::setup_logging(args.has("verbose"));
  const auto out = args.get("out");
  if (!out) throw Error("-o/--out DEMOS.json is required");
  const std::string dir = args.get_or("scenarios", fs::exists("../shared/parkbench/rear_in")
                                                       ? "../shared/parkbench/rear_in"
                                                       : "scenarios");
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
  cli::Progress progress("demonstrations", scenarios.size() * (1 + config.extra_per_scenario),
                         "searches");
  const DemonstrationSet set = generate_demonstrations(
      worlds, train.env, config, [&](int done, int) { progress.update(static_cast<std::size_t>(done)); });
  progress.finish();
  for (const DemonstrationFailure& f : set.failures)
    if (f.logged_start) spdlog::warn("no demonstration from the logged start of {}: {}", f.scenario, f.reason);
  int logged = 0;
  for (const DemonstrationFailure& f : set.failures) logged += f.logged_start ? 1 : 0;
  std::size_t steps = 0;
  for (const rl::Demonstration& d : set.demos) steps += d.actions.size();
  rl::save_demonstrations(set.demos, *out);
  spdlog::info("{} demonstrations ({} primitive steps) from {} searches in {:.1f} s of search; "
               "logged starts solved {}/{}; written to {}",
               set.demos.size(), steps, set.searches, set.search_s,
               static_cast<int>(scenarios.size()) - logged, scenarios.size(), *out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return cli::run_main(demos_main, argc, argv); }
