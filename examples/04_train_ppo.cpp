// 04: train the RL planner for a few seconds. PPO with h = 4 action chunking on one bundled
// scenario at curriculum stage 1 (paper appendix F, Algorithm 1): prints one progress line per
// update and the greedy success rate before and after.
#include <cstdio>
#include <filesystem>

#include "parkbench/io/scenario_io.hpp"
#include "parkbench/rl/callbacks.hpp"
#include "parkbench/rl/trainer.hpp"

int main() {
  using namespace parkbench;
  const Scenario scenario =
      load_scenario(std::filesystem::path(PARKBENCH_EXAMPLE_SCENARIO_DIR) / "angled_slot.json");
  rl::TrainConfig config;
  config.seed = 1;
  config.ppo.n_steps = 64;  // 8 envs x 64 = 512 decisions per update
  config.ppo.batch_size = 64;
  config.ppo.learning_rate = 1e-3;
  config.checkpoint_every = 0;
  rl::Trainer trainer(config, make_worlds({scenario}, config.env));
  std::printf("greedy success before: %.2f\n", trainer.evaluate(50, 7).success_rate);
  trainer.train(rl::StopAfterUpdates(15), rl::OnUpdate([](const rl::TrainProgress& p) {
                  std::printf("%s\n", rl::format_progress(p).c_str());
                }));
  std::printf("greedy success after: %.2f\n", trainer.evaluate(50, 7).success_rate);
  return 0;
}
