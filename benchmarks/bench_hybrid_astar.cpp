// Hybrid A* planning time on a few real ParkBench scenarios (median over repetitions).
//   cmake -DPARKBENCH_BUILD_BENCHMARKS=ON ... && bench_hybrid_astar --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "parkbench/io/scenario_io.hpp"
#include "parkbench/planners/hybrid_astar.hpp"

namespace {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("PARKBENCH_DATA"); env && *env) return env;
  return PARKBENCH_BENCH_SHARED_DIR;
}

//! Scenarios solved quickly by the default configuration, so that each run is short.
const std::vector<std::string> kScenarios = {"1712307156373336040", "1713582781806139544",
                                             "1713942877466113008"};

void BM_HybridAStar(benchmark::State& state, const std::string& name, const std::string& preset) {
  const auto file = data_dir() / (name + ".json");
  if (!std::filesystem::exists(file)) {
    state.SkipWithError(("missing " + file.string()).c_str());
    return;
  }
  const parkbench::Scenario scenario = parkbench::load_scenario(file);
  parkbench::HybridAStar planner(parkbench::HybridAStarConfig::preset(preset));
  parkbench::PlanOptions options;
  std::size_t expansions = 0;
  bool success = true;
  for (auto _ : state) {
    const parkbench::PlanResult r = planner.plan(scenario, options);
    success = success && r.status == parkbench::PlanStatus::Success;
    expansions = planner.last_stats().expansions;
    benchmark::DoNotOptimize(r.path.data());
  }
  state.counters["expansions"] = static_cast<double>(expansions);
  state.counters["success"] = success ? 1.0 : 0.0;
}

int register_all() {
  for (const std::string& name : kScenarios)
    for (const char* preset : {"default", "paper", "paper_new"})
      benchmark::RegisterBenchmark(("HybridAStar/" + std::string(preset) + "/" + name).c_str(),
                                   BM_HybridAStar, name, std::string(preset))
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.5);
  return 0;
}
const int registered = register_all();

}  // namespace

BENCHMARK_MAIN();
