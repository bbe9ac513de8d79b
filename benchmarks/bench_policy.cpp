// Policy network timings: the planner's single-observation act() (target <= 50 us with the
// default 64-point network) and PPO's batched forward + backward throughput.
//   cmake -B build -DPARKBENCH_BUILD_BENCHMARKS=ON && cmake --build build --target bench_policy
//   build/bin/bench_policy --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "parkbench/rl/policy_network.hpp"

namespace {

using parkbench::Observation;
using parkbench::Rng;
using namespace parkbench::rl;

Observation random_observation(Rng& rng, const NetworkConfig& c, int valid) {
  Observation o;
  for (int i = 0; i < c.ego_dim; ++i) o.ego.push_back(static_cast<float>(rng.uniform(-1, 1)));
  for (int n = 0; n < c.max_points; ++n) {
    for (int k = 0; k < c.point_dim; ++k)
      o.points.push_back(n < valid ? static_cast<float>(rng.uniform(-1, 1)) : 0.0f);
    o.mask.push_back(n < valid ? 1.0f : 0.0f);
  }
  return o;
}

// Argument: number of valid points (64 = all, the worst case).
void BM_Act(benchmark::State& state) {
  const NetworkConfig config;
  const PolicyNetwork net(config, 1);
  Rng rng(2);
  const Observation obs = random_observation(rng, config, static_cast<int>(state.range(0)));
  ActWorkspace ws;
  SingleOutput out;
  net.act(obs, ws, out);
  for (auto _ : state) {
    net.act(obs, ws, out);
    benchmark::DoNotOptimize(out.logits.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Act)->Arg(64)->Arg(32)->Arg(0)->Unit(benchmark::kMicrosecond);

std::vector<Observation> random_batch(const NetworkConfig& config, int batch) {
  Rng rng(3);
  std::vector<Observation> observations;
  for (int i = 0; i < batch; ++i)
    observations.push_back(random_observation(rng, config, static_cast<int>(rng.below(65))));
  return observations;
}

// The batched forward alone (rollout collection evaluates B envs at once).
void BM_Forward(benchmark::State& state) {
  const NetworkConfig config;
  const PolicyNetwork net(config, 1);
  const int batch_size = static_cast<int>(state.range(0));
  ObservationBatch batch;
  batch.pack(config, random_batch(config, batch_size));
  ForwardCache cache;
  NetworkOutput out;
  for (auto _ : state) {
    net.forward(batch, cache, out);
    benchmark::DoNotOptimize(out.logits.data());
  }
  state.SetItemsProcessed(state.iterations() * batch_size);
}
BENCHMARK(BM_Forward)->Arg(1)->Arg(256)->Unit(benchmark::kMicrosecond);

// One PPO minibatch: forward, backward and zero_grad (samples/s in items_per_second).
void BM_ForwardBackward(benchmark::State& state) {
  const NetworkConfig config;
  PolicyNetwork net(config, 1);
  const int batch_size = static_cast<int>(state.range(0));
  ObservationBatch batch;
  batch.pack(config, random_batch(config, batch_size));
  ForwardCache cache;
  NetworkOutput out;
  const Mat<float> dlogits = Mat<float>::Constant(config.logits_size(), batch_size, 0.01f);
  const Vec<float> dvalues = Vec<float>::Constant(batch_size, 0.1f);
  for (auto _ : state) {
    net.zero_grad();
    net.forward(batch, cache, out);
    net.backward(cache, dlogits, dvalues);
    benchmark::DoNotOptimize(net.gradients().data());
  }
  state.SetItemsProcessed(state.iterations() * batch_size);
}
BENCHMARK(BM_ForwardBackward)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
