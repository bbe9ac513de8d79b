// ParkingEnv::step throughput, observation included: single thread, real ParkBench scenes,
// uniformly random primitives, auto-reset on termination or truncation (as a vector env does).
// The argument picks the observation's point selection: 0 = Nearest, 1 = Sectors (default).
// Target: >= 200,000 steps/s. Run:
//   build/bin/bench_env --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "bench_support.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/scenario_io.hpp"

namespace {

using namespace parkbench;

using bench::data_dir;
using bench::worlds;

EnvConfig config_for(const benchmark::State& state) {
  EnvConfig config;
  config.observation.selection =
      state.range(0) == 0 ? PointSelection::Nearest : PointSelection::Sectors;
  return config;
}

void BM_EnvStep(benchmark::State& state) {
  ParkingEnv env(worlds(), config_for(state));
  Rng rng(12345);
  StepResult out;
  env.reset(12345, {}, out);
  std::int64_t episodes = 0;
  for (auto _ : state) {
    int action = static_cast<int>(rng.below(kNumPrimitives));
    env.step(&action, out);
    if (out.terminated || out.truncated) {
      env.reset(std::nullopt, {}, out);
      ++episodes;
    }
    benchmark::DoNotOptimize(out.reward);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["episodes"] = static_cast<double>(episodes);
}
BENCHMARK(BM_EnvStep)->Arg(0)->Arg(1)->MinTime(1.0);

//! The observation alone (point query + ego-frame transform), for attribution.
void BM_EnvObserve(benchmark::State& state) {
  ParkingEnv env(worlds(), config_for(state));
  Rng rng(777);
  StepResult out;
  env.reset(777, {}, out);
  std::int64_t t = 0;
  for (auto _ : state) {
    env.observe(out.observation);
    benchmark::DoNotOptimize(out.observation.points.data());
    if (++t % 64 == 0) {  // move on now and then (amortised: 1/64 of a step per iteration)
      int action = static_cast<int>(rng.below(kNumPrimitives));
      env.step(&action, out);
      if (out.terminated || out.truncated) env.reset(std::nullopt, {}, out);
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EnvObserve)->Arg(0)->Arg(1)->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
