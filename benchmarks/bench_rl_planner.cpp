// The two shipped policies as planners (the default generalist, never trained on ParkBench, and
// the ParkBench-trained one of the paper's table): one whole rollout per logged start of
// ParkBench (the bundled scenarios when ParkBench is absent), for each RL preset: greedy (the
// paper's planner), with the safety shield, with the shield and the goal shot, and with sampled
// retries on top. Reported: time per plan (all scenarios, one core), successes, the shield's
// interventions and the plans that ended with a goal shot.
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

//! `model`: the folder under models/ that holds the policy.pbck.
void BM_PlanAllScenarios(benchmark::State& state, const std::string& model,
                         const std::string& preset) {
  parkbench::RlPlannerConfig config = parkbench::RlPlannerConfig::preset(preset);
  config.policy =
      (std::filesystem::path(PARKBENCH_BENCH_MODELS_DIR) / model / "policy.pbck").string();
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

// One benchmark per policy and preset: BM_PlanAllScenarios/<model>_<preset>.
int main(int argc, char** argv) {
  for (const char* model : {"generalist", "ppo_cl_chunk_demo"})
    for (const char* preset : {"greedy", "shielded", "shielded_shot", "retry"})
      benchmark::RegisterBenchmark(
          ("BM_PlanAllScenarios/" + std::string(model) + "_" + preset).c_str(), BM_PlanAllScenarios,
          std::string(model), std::string(preset))
          ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
