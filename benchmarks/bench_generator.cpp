// Scene generator throughput, single-threaded: generate_scene alone (target: >= 200 scenes per
// second per core before the solvability check), generate plus the ParkBench JSON text, the
// solvability check on its own, per family and level (medium beside real_lot, in one run), and
// one episode's scene of a SceneStream (generation and check, retries included). Each runs 5
// times and reports median and spread.
//
//   cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPARKBENCH_BUILD_BENCHMARKS=ON
//   cmake --build build --target bench_generator && ./build/bin/bench_generator
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/generator/scene_stream.hpp"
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
const char* const kLevels[] = {"medium", "real_lot"};
std::string level_of(const benchmark::State& state) {
  return kLevels[static_cast<std::size_t>(state.range(1))];
}
std::string label_of(const benchmark::State& state) {
  return std::string(to_string(family_of(state))) + "/" + level_of(state);
}

void BM_GenerateScene(benchmark::State& state) {
  const Family family = family_of(state);
  std::size_t index = 0;
  for (auto _ : state) {
    Scenario scene = generate_scene(config(), family, level_of(state), 0, index++);
    benchmark::DoNotOptimize(scene);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel(label_of(state));
}

void BM_GenerateSceneJson(benchmark::State& state) {
  const Family family = family_of(state);
  std::size_t index = 0;
  for (auto _ : state) {
    std::string text =
        scenario_to_json(generate_scene(config(), family, level_of(state), 0, index++));
    benchmark::DoNotOptimize(text);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel(label_of(state));
}

//! The check over a fixed cycle of 32 scenes (the same scenes in every repetition), with the
//! level's Hybrid A* preset.
void BM_CheckSolvable(benchmark::State& state) {
  const Family family = family_of(state);
  const std::string level = level_of(state);
  const std::string& preset = config().level(family, level).check_hybrid_preset;
  std::vector<Scenario> scenes;
  for (std::size_t i = 0; i < 32; ++i)
    scenes.push_back(generate_scene(config(), family, level, 0, i));
  std::size_t k = 0, solved = 0;
  for (auto _ : state) {
    const SolvabilityResult r = check_solvable(scenes[k++ % scenes.size()], config(), preset);
    solved += r.solved ? 1 : 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["solved_fraction"] =
      static_cast<double>(solved) / static_cast<double>(state.iterations());
  state.SetLabel(label_of(state));
}

//! What a training episode waits for: SceneStream::scene, generation and check of as many
//! candidates as the episode needs. Episodes 0, 1, ... in every repetition (the same scenes).
void BM_StreamScene(benchmark::State& state) {
  StreamRequest request;
  request.family = family_of(state);
  request.level = level_of(state);
  request.seed = 0;
  request.mirror_share = 0.5;
  const SceneStream stream(config(), request);
  std::uint64_t episode = 0;
  for (auto _ : state) {
    Scenario scene = stream.scene(episode++);
    benchmark::DoNotOptimize(scene);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetLabel(label_of(state));
}

void families(benchmark::internal::Benchmark* b) {
  for (int level = 0; level < 2; ++level)
    for (int f = 0; f < 4; ++f) b->Args({f, level});
  b->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_GenerateScene)->Apply(families);
BENCHMARK(BM_GenerateSceneJson)->Apply(families);
// 32 iterations = each scene of the cycle once per repetition.
BENCHMARK(BM_CheckSolvable)->Apply(families)->Iterations(32);
BENCHMARK(BM_StreamScene)->Apply(families)->Iterations(32);

}  // namespace

BENCHMARK_MAIN();
