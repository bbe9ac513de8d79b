// The shipped policy as a planner: one whole rollout per logged start of ParkBench (the bundled
// scenarios when ParkBench is absent), for each RL preset: greedy (the paper's planner), with the
// safety shield, with the shield and the goal shot, and with sampled retries on top.
// Reported: time per plan (all scenarios, one core), successes, the shield's interventions and
// the plans that ended with a goal shot.
//   cmake -DPARKBENCH_BUILD_BENCHMARKS=ON ... && bench_rl_planner --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner.hpp"

namespace {

const std::vector<parkbench::Scenario>& scenarios() {
  static const std::vector<parkbench::Scenario> all = [] {
    const std::filesystem::path shared = PARKBENCH_BENCH_SHARED_DIR;
    return parkbench::load_scenario_dir(std::filesystem::exists(shared)
                                            ? shared
                                            : std::filesystem::path(PARKBENCH_BENCH_SCENARIO_DIR));
  }();
  return all;
}

void BM_PlanAllScenarios(benchmark::State& state, const std::string& preset) {
  parkbench::RlPlannerConfig config = parkbench::RlPlannerConfig::preset(preset);
  config.policy = PARKBENCH_BENCH_SHIPPED_POLICY;
  parkbench::RlPlanner planner(config);
  const auto& cases = scenarios();
  int successes = 0;
  long interventions = 0;
  int shots = 0;
  for (auto _ : state) {
    successes = 0;
    interventions = 0;
    shots = 0;
    for (const parkbench::Scenario& s : cases) {
      const parkbench::PlanResult r = planner.plan(s, {});
      successes += r.status == parkbench::PlanStatus::Success ? 1 : 0;
      interventions += planner.shield_interventions();
      shots += r.status == parkbench::PlanStatus::Success && planner.ended_with_shot() ? 1 : 0;
      benchmark::DoNotOptimize(r.path.data());
    }
  }
  const double n = static_cast<double>(cases.size());
  state.counters["plans"] = n;
  state.counters["successes"] = successes;
  state.counters["interventions/plan"] = static_cast<double>(interventions) / n;
  state.counters["shots"] = shots;
  state.counters["time/plan"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK_CAPTURE(BM_PlanAllScenarios, greedy, std::string("greedy"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanAllScenarios, shielded, std::string("shielded"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanAllScenarios, shielded_shot, std::string("shielded_shot"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanAllScenarios, retry, std::string("retry"))->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
