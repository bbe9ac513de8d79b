// Proof that the PPO trainer learns: from scratch, on one bundled scenario at curriculum stage 1,
// the greedy success rate climbs from below 20 % to at least 80 %, for three seeds, within the
// CI time budget (about 2 minutes on 2 cores in total).
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>

#include "parkbench/io/scenario_io.hpp"
#include "parkbench/rl/callbacks.hpp"
#include "parkbench/rl/trainer.hpp"
#include "test_support.hpp"

using namespace parkbench;
using namespace parkbench::rl;

namespace {
TrainConfig learning_config(std::uint64_t seed) {
  TrainConfig c;
  c.seed = seed;
  c.num_envs = 8;
  c.num_threads = 2;
  c.ppo.n_steps = 64;
  // Faster than the paper's settings so that CI sees the whole climb in seconds: more, smaller
  // minibatches (64) and a larger step size (1e-3). The PPO maths is the same.
  c.ppo.batch_size = 64;
  c.ppo.learning_rate = 1e-3;
  c.checkpoint_every = 0;
  c.start_stage = 1;
  c.total_env_steps = 3'000'000;
  // Stay in stage 1 however well it goes: the test measures stage-1 success.
  c.curriculum.rule = PromotionRule::FixedSchedule;
  c.curriculum.stage_env_steps.assign(c.curriculum.stages.size() - 1, 1'000'000'000'000LL);
  c.curriculum.replay_fraction = 0.0;
  return c;
}
}  // namespace

TEST_CASE("PPO learns stage 1 of one scenario from scratch", "[learning][slow]") {
  const auto files = test::json_files(test::bundled_dir());
  REQUIRE(!files.empty());
  const Scenario scenario = load_scenario(files.front());
  const std::uint64_t seed = GENERATE(1u, 2u, 3u);
  INFO("seed " << seed << ", scenario " << scenario.name);
  TrainConfig config = learning_config(seed);
  Trainer trainer(config, make_worlds({scenario}, config.env));
  // "From scratch" is the untrained stochastic policy (what PPO starts exploring with); the
  // greedy arg-max of random weights is one fixed action sequence and says little.
  const double before = trainer.evaluate(100, 777, false).success_rate;
  std::printf("seed %llu: success before training %.2f\n", static_cast<unsigned long long>(seed),
              before);
  CHECK(before < 0.2);
  double after = 0.0;
  const auto start = std::chrono::steady_clock::now();
  // Train in bursts of 5 updates and evaluate greedily; stop as soon as the policy is good
  // enough. The budget is in updates, not seconds, so the outcome never depends on the machine.
  for (int round = 0; round < 12 && after < 0.8; ++round) {
    trainer.train(StopAfterUpdates(5), OnUpdate([](const TrainProgress& p) {
                    if (p.update % 5 == 0)
                      std::printf("  %s | collect %.2fs learn %.2fs\n", format_progress(p).c_str(),
                                  p.collect_s, p.learn_s);
                  }));
    const EvalResult eval = trainer.evaluate(50, 777);
    after = eval.success_rate;
    std::printf("   eval: success %.2f collision %.2f oob %.2f truncated %.2f length %.1f\n",
                eval.success_rate, eval.collision_rate, eval.out_of_bounds_rate,
                eval.truncated_rate, eval.mean_length);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("seed %llu: %lld updates, %.0f s, greedy success %.2f\n",
                static_cast<unsigned long long>(seed), static_cast<long long>(trainer.updates()),
                elapsed, after);
  }
  CHECK(after >= 0.8);
}
