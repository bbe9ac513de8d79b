// Scene generator throughput, single-threaded: generate_scene alone (the target: >= 200
// scenes per second per core before the solvability check), generate plus the ParkBench JSON
// text, and the solvability check on its own, per family (medium level). Each runs 5 times and
// reports median and spread.
//
//   cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPARKBENCH_BUILD_BENCHMARKS=ON
//   cmake --build build --target bench_generator && ./build/bin/bench_generator
#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/generator/solvability.hpp"
#include "parkbench/io/scenario_io.hpp"

namespace {

using namespace parkbench;
using namespace parkbench::generator;

const GeneratorConfig& config() {
  static const GeneratorConfig c = default_generator_config();
  return c;
}

Family family_of(const benchmark::State& state) { return static_cast<Family>(state.range(0)); }

void BM_GenerateScene(benchmark::State& state) {
  const Family family = family_of(state);
  std::size_t index = 0;
  for (auto _ : state) {
    Scenario scene = generate_scene(config(), family, "medium", 0, index++);
    benchmark::DoNotOptimize(scene);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel(to_string(family));
}

void BM_GenerateSceneJson(benchmark::State& state) {
  const Family family = family_of(state);
  std::size_t index = 0;
  for (auto _ : state) {
    std::string text = scenario_to_json(generate_scene(config(), family, "medium", 0, index++));
    benchmark::DoNotOptimize(text);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel(to_string(family));
}

//! The check over a fixed cycle of 32 medium scenes (the same scenes in every repetition).
void BM_CheckSolvable(benchmark::State& state) {
  const Family family = family_of(state);
  std::vector<Scenario> scenes;
  for (std::size_t i = 0; i < 32; ++i)
    scenes.push_back(generate_scene(config(), family, "medium", 0, i));
  std::size_t k = 0, solved = 0;
  for (auto _ : state) {
    const SolvabilityResult r = check_solvable(scenes[k++ % scenes.size()], config());
    solved += r.solved ? 1 : 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["solved_fraction"] =
      static_cast<double>(solved) / static_cast<double>(state.iterations());
  state.SetLabel(to_string(family));
}

void families(benchmark::internal::Benchmark* b) {
  for (int f = 0; f < 4; ++f) b->Arg(f);
  b->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_GenerateScene)->Apply(families);
BENCHMARK(BM_GenerateSceneJson)->Apply(families);
// 32 iterations = each scene of the cycle once per repetition.
BENCHMARK(BM_CheckSolvable)->Apply(families)->Iterations(32);

}  // namespace

BENCHMARK_MAIN();
