// The stages of a training step, one benchmark each, with configs/generalist.json's network
// (trunk 128 wide, ReLU; 64 sector points), so that docs/training_speed.md can say which stage
// a change made faster (env step and observation: bench_env; the full update and end to end:
// bench_ppo). Real ParkBench observations, as training sees them.
//   BM_Inference/B      the trainer's acting path: one batched forward over B envs' observations;
//                       items/s = observations/s (time per observation = 1 / items_per_second)
//   BM_Act              the planner's single-observation act() on the same observations
//   BM_Forward/B        PPO's forward of a B-sample shard
//   BM_Backward/B       PPO's backward of a B-sample shard (after one forward)
//   BM_AdamStep         one Adam step over all parameters
//   BM_Gae              returns and advantages of a 128 x 8 rollout
//   BM_Kernels/I        rl/dense_kernels.hpp's affine on the point encoder's second layer
//                       (32 x 32 on 4096 points), I = 0 generic, 1 AVX2 + FMA
// Run:
//   cmake -B build -DCMAKE_BUILD_TYPE=Release -DPARKBENCH_BUILD_BENCHMARKS=ON
//   cmake --build build --target bench_training_stages
//   build/bin/bench_training_stages --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bench_support.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/rl/adam.hpp"
#include "parkbench/rl/policy_network.hpp"
#include "parkbench/rl/ppo.hpp"
#include "parkbench/rl/rollout_buffer.hpp"
#include "parkbench/rl/trainer.hpp"
// (Guarded so that this file also builds on the code before the kernels, for before/after runs.)
#if __has_include("parkbench/rl/dense_kernels.hpp")
#include "parkbench/rl/dense_kernels.hpp"
#define PARKBENCH_BENCH_KERNELS 1
#endif

namespace {

using namespace parkbench;
using namespace parkbench::rl;

//! The generalist's network for the ParkBench env (trunk 128, ReLU).
NetworkConfig generalist_network() {
  TrainConfig config;
  config.network.trunk_hidden = 128;
  config.network.trunk_activation = Activation::ReLU;
  ActionChunking chunked(std::make_unique<ParkingEnv>(bench::worlds()), config.chunking);
  return effective_network_config(config, chunked.observation_space(), chunked.action_space());
}

//! `count` observations along random-action episodes in the ParkBench scenes (observations of
//! the chunking wrapper, as the trainer sees them).
const std::vector<Observation>& observations(int count = 1024) {
  static const std::vector<Observation> all = [count] {
    TrainConfig config;
    ActionChunking env(std::make_unique<ParkingEnv>(bench::worlds()), config.chunking);
    Rng rng(5);
    StepResult r;
    env.reset(std::uint64_t{9}, {}, r);
    std::vector<Observation> out;
    std::vector<int> actions(static_cast<std::size_t>(env.action_space().heads));
    while (static_cast<int>(out.size()) < count) {
      out.push_back(r.observation);
      for (int& a : actions) a = static_cast<int>(rng.below(8));
      env.step(actions.data(), r);
      if (r.terminated || r.truncated) env.reset(std::nullopt, {}, r);
    }
    return out;
  }();
  return all;
}

ObservationBatch batch_of(const NetworkConfig& config, int size, int first = 0) {
  const std::vector<Observation>& all = observations();
  std::vector<Observation> chosen(all.begin() + first, all.begin() + first + size);
  ObservationBatch batch;
  batch.pack(config, chosen);
  return batch;
}

void BM_Inference(benchmark::State& state) {
  const NetworkConfig config = generalist_network();
  const PolicyNetwork net(config, 1);
  const int size = static_cast<int>(state.range(0));
  const ObservationBatch batch = batch_of(config, size);
  ForwardCache cache;
  NetworkOutput out;
  for (auto _ : state) {
    net.forward(batch, cache, out);
    benchmark::DoNotOptimize(out.logits.data());
  }
  state.SetItemsProcessed(state.iterations() * size);
}
BENCHMARK(BM_Inference)->Arg(8)->Arg(4)->Unit(benchmark::kMicrosecond);

void BM_Act(benchmark::State& state) {
  const NetworkConfig config = generalist_network();
  const PolicyNetwork net(config, 1);
  const std::vector<Observation>& all = observations();
  ActWorkspace ws;
  SingleOutput out;
  std::size_t i = 0;
  for (auto _ : state) {
    net.act(all[i], ws, out);
    benchmark::DoNotOptimize(out.logits.data());
    i = (i + 1) % 256;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Act)->Unit(benchmark::kMicrosecond);

void BM_Forward(benchmark::State& state) {
  const NetworkConfig config = generalist_network();
  const PolicyNetwork net(config, 1);
  const int size = static_cast<int>(state.range(0));
  const ObservationBatch batch = batch_of(config, size);
  ForwardCache cache;
  NetworkOutput out;
  for (auto _ : state) {
    net.forward(batch, cache, out);
    benchmark::DoNotOptimize(out.logits.data());
  }
  state.SetItemsProcessed(state.iterations() * size);
}
BENCHMARK(BM_Forward)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);

void BM_Backward(benchmark::State& state) {
  const NetworkConfig config = generalist_network();
  PolicyNetwork net(config, 1);
  const int size = static_cast<int>(state.range(0));
  const ObservationBatch batch = batch_of(config, size);
  ForwardCache cache;
  NetworkOutput out;
  net.forward(batch, cache, out);
  const Mat<float> dlogits = Mat<float>::Constant(config.logits_size(), size, 0.01f);
  const Vec<float> dvalues = Vec<float>::Constant(size, 0.1f);
  for (auto _ : state) {
    net.zero_grad();
    net.backward(cache, dlogits, dvalues);
    benchmark::DoNotOptimize(net.gradients().data());
  }
  state.SetItemsProcessed(state.iterations() * size);
}
BENCHMARK(BM_Backward)->Arg(64)->Arg(256)->Unit(benchmark::kMicrosecond);

void BM_AdamStep(benchmark::State& state) {
  const NetworkConfig config = generalist_network();
  PolicyNetwork net(config, 1);
  Adam adam(AdamConfig{}, net.num_parameters());
  net.gradients().setConstant(1e-3f);
  for (auto _ : state) {
    adam.step(net.parameters(), net.gradients());
    benchmark::DoNotOptimize(net.parameters().data());
  }
  state.SetItemsProcessed(state.iterations() * net.num_parameters());
}
BENCHMARK(BM_AdamStep)->Unit(benchmark::kMicrosecond);

void BM_Gae(benchmark::State& state) {
  const NetworkConfig config = generalist_network();
  const int steps = 128, envs = 8;
  RolloutBuffer buffer(config, steps, envs);
  Rng rng(3);
  const std::vector<Observation>& all = observations();
  std::vector<int> actions(static_cast<std::size_t>(config.action_heads), 0);
  for (int t = 0; t < steps; ++t) {
    for (int e = 0; e < envs; ++e) {
      buffer.set_observation(e, all[static_cast<std::size_t>(t * envs + e)]);
      buffer.set_transition(e, actions.data(), -1.0f, static_cast<float>(rng.uniform()),
                            static_cast<float>(rng.uniform(-1, 1)), rng.below(50) == 0);
    }
    buffer.advance();
  }
  const std::vector<float> last(static_cast<std::size_t>(envs), 0.5f);
  for (auto _ : state) {
    buffer.compute_returns_and_advantages(last.data(), 0.99, 0.95);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * steps * envs);
}
BENCHMARK(BM_Gae)->Unit(benchmark::kMicrosecond);

#ifdef PARKBENCH_BENCH_KERNELS
void BM_Kernels(benchmark::State& state) {
  const auto isa = state.range(0) == 0 ? kernels::Isa::Generic : kernels::Isa::Avx2Fma;
  if (!kernels::supported(isa)) {
    state.SkipWithError("this CPU has no AVX2 + FMA");
    return;
  }
  const kernels::Isa before = kernels::active_isa();
  kernels::set_isa(isa);
  const int out = 32, in = 32, n = 4096;
  std::vector<float> w(static_cast<std::size_t>(out * in), 0.01f), b(out, 0.1f),
      x(static_cast<std::size_t>(in) * n, 0.5f), y(static_cast<std::size_t>(out) * n);
  for (auto _ : state) {
    kernels::affine(w.data(), b.data(), out, in, x.data(), in, n, y.data(), true);
    benchmark::DoNotOptimize(y.data());
  }
  kernels::set_isa(before);
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * out * in * n * state.iterations(), benchmark::Counter::kIsRate,
                         benchmark::Counter::kIs1000);
}
BENCHMARK(BM_Kernels)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace

BENCHMARK_MAIN();
