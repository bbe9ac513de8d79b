// Training throughput (docs/training.md, "Throughput"):
//   BM_PpoUpdate   one PPO update (defaults: 10 epochs, minibatch 256) on a full buffer of 1024
//                  transitions of real ParkBench observations; samples/s = 10 * 1024 / time.
//   BM_TrainE2E/T  Trainer::train() with the defaults (8 envs, h = 4, 128 steps per env, 10
//                  epochs) on real scenes, T threads: primitive env steps/s, collection + update.
//   BM_TrainE2EGeneralist/T/E/B  the same with configs/generalist.json's settings (PPO with
//                  target_kl and the cloning term, network, env with the exact action mask,
//                  automatic curriculum, 8 envs) on the ParkBench scenes with their bundled
//                  demonstrations; validation off (profiled apart, docs/training_speed.md); T
//                  threads, E PPO epochs of minibatches of B.
// Target: >= 55,000 primitive env steps/s end to end on 2 threads with the recipe
// (BM_TrainE2EGeneralist/2/4/512). Run:
//   cmake -B build -DCMAKE_BUILD_TYPE=Release -DPARKBENCH_BUILD_BENCHMARKS=ON
//   cmake --build build --target bench_ppo
//   build/bin/bench_ppo --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "bench_support.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/rl/ppo.hpp"
#include "parkbench/rl/trainer.hpp"

namespace {

using namespace parkbench;
using namespace parkbench::rl;

using bench::data_dir;
using bench::worlds;

// A full default-sized buffer (128 steps x 8 envs) of real observations: 8 ParkingEnvs driven by
// the policy's sampled first primitive, so the valid-point counts are those training sees.
void fill_buffer(const PolicyNetwork& net, RolloutBuffer& buffer, Rng& rng) {
  const NetworkConfig& c = net.config();
  const int n = buffer.n_envs();
  std::vector<ParkingEnv> envs;
  std::vector<StepResult> results(static_cast<std::size_t>(n));
  for (int e = 0; e < n; ++e) {
    envs.emplace_back(worlds());
    envs.back().reset(static_cast<std::uint64_t>(100 + e), {},
                      results[static_cast<std::size_t>(e)]);
  }
  ObservationBatch batch;
  batch.resize(c, n);
  ForwardCache cache;
  NetworkOutput out;
  std::vector<int> actions(static_cast<std::size_t>(c.action_heads));
  buffer.reset();
  while (!buffer.full()) {
    for (int e = 0; e < n; ++e) {
      batch.set(e, results[static_cast<std::size_t>(e)].observation);
      buffer.set_observation(e, results[static_cast<std::size_t>(e)].observation);
    }
    net.forward(batch, cache, out);
    for (int e = 0; e < n; ++e) {
      StepResult& r = results[static_cast<std::size_t>(e)];
      const float log_prob =
          sample_actions(out.logits.data() + static_cast<long>(e) * c.logits_size(), c.action_heads,
                         c.action_choices, rng, actions.data());
      envs[static_cast<std::size_t>(e)].step(actions.data(), r);
      const bool done = r.terminated || r.truncated;
      buffer.set_transition(e, actions.data(), log_prob, out.values[e],
                            static_cast<float>(r.reward), done);
      if (done) envs[static_cast<std::size_t>(e)].reset(std::nullopt, {}, r);
    }
    buffer.advance();
  }
  const std::vector<float> last_values(static_cast<std::size_t>(n), 0.0f);
  buffer.compute_returns_and_advantages(last_values.data(), 1.0, 0.95);
}

void BM_PpoUpdate(benchmark::State& state) {
  TrainConfig defaults;
  ActionChunking chunked(std::make_unique<ParkingEnv>(worlds()), defaults.chunking);
  const NetworkConfig config =
      effective_network_config(defaults, chunked.observation_space(), chunked.action_space());
  PolicyNetwork net(config, 1);
  RolloutBuffer buffer(config, defaults.ppo.n_steps, defaults.num_envs);
  Rng rng(7);
  fill_buffer(net, buffer, rng);
  Ppo ppo(net, defaults.ppo, static_cast<int>(state.range(0)));
  ppo.update(buffer, rng);  // warm-up: scratch grows once
  for (auto _ : state) {
    const UpdateStats stats = ppo.update(buffer, rng);
    benchmark::DoNotOptimize(stats.loss);
  }
  const double samples = static_cast<double>(defaults.ppo.n_epochs) * buffer.size();
  state.counters["samples_per_s"] = benchmark::Counter(
      samples * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// Argument: threads.
BENCHMARK(BM_PpoUpdate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

//! Stops train() after one update, so each benchmark iteration is one collect + update.
class StopAfterOne : public TrainCallback {
public:
  bool on_update(Trainer&, const TrainProgress&) override { return true; }
};

void BM_TrainE2E(benchmark::State& state) {
  TrainConfig config;  // defaults: 8 envs, h = 4, 1024 transitions, 10 epochs, minibatch 256
  config.num_threads = static_cast<int>(state.range(0));
  config.total_env_steps = std::int64_t{1} << 40;
  config.seed = 11;
  Trainer trainer(config, worlds());
  StopAfterOne stop;
  trainer.train(stop);  // warm-up
  const std::int64_t before = trainer.env_steps();
  for (auto _ : state) trainer.train(stop);
  state.counters["env_steps_per_s"] = benchmark::Counter(
      static_cast<double>(trainer.env_steps() - before), benchmark::Counter::kIsRate);
}
// Argument: threads.
BENCHMARK(BM_TrainE2E)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_TrainE2EGeneralist(benchmark::State& state) {
  TrainConfig config =
      io::load_config<TrainConfig>(PARKBENCH_BENCH_SOURCE_DIR "/configs/generalist.json");
  config.num_threads = static_cast<int>(state.range(0));
  config.ppo.n_epochs = static_cast<int>(state.range(1));
  config.ppo.batch_size = static_cast<int>(state.range(2));
  config.total_env_steps = std::int64_t{1} << 40;
  config.seed = 11;
  // With the mask, whose env work per decision the trainer pays (the recipe has it; set here so
  // that the benchmark measures the same work whatever the config's env says).
  config.env.action_mask = ActionMaskKind::Exact;
  config.validation.every_updates = 0;  // needs generated validation scenes
  config.expert.enabled = false;        // the pipeline's phase, not the trainer's
  config.demonstrations =
      PARKBENCH_BENCH_SOURCE_DIR "/experiments/ppo_cl_chunk_demo/demonstrations.json";
  Trainer trainer(config, worlds());
  StopAfterOne stop;
  for (int i = 0; i < 3; ++i) trainer.train(stop);  // warm-up
  const std::int64_t before = trainer.env_steps();
  for (auto _ : state) trainer.train(stop);
  state.counters["env_steps_per_s"] = benchmark::Counter(
      static_cast<double>(trainer.env_steps() - before), benchmark::Counter::kIsRate);
}
// Arguments: threads, PPO epochs, minibatch: the recipe's 4 of 512, and the 10 of 256 that the
// default policy trained with (experiments/generalist, experiments/real_lots_demos).
BENCHMARK(BM_TrainE2EGeneralist)
    ->Args({1, 4, 512})
    ->Args({2, 4, 512})
    ->Args({2, 10, 256})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(4.0);

}  // namespace

BENCHMARK_MAIN();
