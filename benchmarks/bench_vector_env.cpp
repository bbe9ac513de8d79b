// VectorEnv::step throughput: 8 ParkingEnvs on one thread, real ParkBench scenes, uniformly
// random primitives, same-step auto-reset: the C++ side of benchmarks/bench_python.py.
// Arguments: observe (1: step with the observation, 0: VectorEnvConfig::observe = false) and
// the point selection (0 = Nearest, 1 = Sectors, the default). Rates are primitive env steps.
//   build/bin/bench_vector_env --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bench_support.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/env/vector_env.hpp"

namespace {

using namespace parkbench;

void BM_VectorEnvStep(benchmark::State& state) {
  constexpr int kEnvs = 8;
  EnvConfig config;
  config.observation.selection =
      state.range(1) == 0 ? PointSelection::Nearest : PointSelection::Sectors;
  const WorldSet worlds = make_worlds(load_scenario_dir(bench::data_dir()), config);
  VectorEnvConfig vc{kEnvs, 1};
  vc.observe = state.range(0) != 0;
  VectorEnv envs([&](int) { return std::make_unique<ParkingEnv>(worlds, config); }, vc);
  envs.reset(12345);
  Rng rng(12345);
  std::vector<int> actions(kEnvs);
  for (auto _ : state) {
    for (int& a : actions) a = static_cast<int>(rng.below(kNumPrimitives));
    envs.step(actions.data());
    benchmark::DoNotOptimize(envs.rewards());
  }
  state.SetItemsProcessed(state.iterations() * kEnvs);
  state.counters["steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * kEnvs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VectorEnvStep)->Args({1, 1})->Args({1, 0})->Args({0, 1})->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
