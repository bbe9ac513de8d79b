// Per-scene planning time of Hybrid A* (default) against OMPL's RRT-Connect (first solution, then
// its simplifier, as ompl_rrtconnect in the registry), on every scenario of the data folder, one
// thread, 1 s budget. After the runs it prints, for the scenes both solve, the per-scene ratio
// RRT-Connect time / Hybrid A* time and its median (> 1: Hybrid A* is faster).
//   cmake -DPARKBENCH_BUILD_BENCHMARKS=ON ... && bench_planners_ompl
//   (PARKBENCH_DATA=DIR for another folder; --benchmark_filter=SCENE for one scene)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/ompl_planner.hpp"

namespace {

using parkbench::PlanStatus;

const std::vector<parkbench::Scenario>& scenarios() {
  static const std::vector<parkbench::Scenario> all =
      parkbench::load_scenario_dir(parkbench::bench::data_dir());
  return all;
}

//! Per benchmark name, the mean time per plan() [s] and whether every call succeeded.
struct Outcome {
  double wall_s{0.0};  //!< steady-clock time per call [s]
  double cpu_s{
      0.0};  //!< this process's CPU time per call [s]: the one-core figure on a busy machine
  bool success{false};
};
std::map<std::string, Outcome>& outcomes() {
  static std::map<std::string, Outcome> map;
  return map;
}

void BM_Plan(benchmark::State& state, const parkbench::Scenario* scenario, bool ompl) {
  std::unique_ptr<parkbench::Planner> planner;
  if (ompl) {
    if (!parkbench::ompl_available()) {
      state.SkipWithError("built without OMPL (-DPARKBENCH_WITH_OMPL=ON)");
      return;
    }
    planner = parkbench::make_ompl_planner({});
  } else {
    planner = std::make_unique<parkbench::HybridAStar>();
  }
  parkbench::PlanOptions options;
  options.time_budget_s = 1.0;
  bool success = true;
  for (auto _ : state) {
    const parkbench::PlanResult r = planner->plan(*scenario, options);
    success = success && r.status == PlanStatus::Success;
    benchmark::DoNotOptimize(r.path.data());
  }
  state.counters["success"] = success ? 1.0 : 0.0;
}

//! Keeps each run's time for the ratio table printed after the console output.
class RatioReporter : public benchmark::ConsoleReporter {
public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred || run.run_type != Run::RT_Iteration) continue;
      const auto it = run.counters.find("success");
      outcomes()[run.run_name.function_name] = {
          // "RRTConnect/<scene>", no "/iterations:3"
          run.GetAdjustedRealTime() / 1e3, run.GetAdjustedCPUTime() / 1e3,  // reported in ms
          it != run.counters.end() && it->second.value > 0.5};
    }
    benchmark::ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  for (const parkbench::Scenario& s : scenarios())
    for (const bool ompl : {false, true})
      benchmark::RegisterBenchmark(((ompl ? "RRTConnect/" : "HybridAStar/") + s.name).c_str(),
                                   BM_Plan, &s, ompl)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(3);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::vector<double> ratios, cpu_ratios;
  int hybrid_only = 0, ompl_only = 0;
  for (const parkbench::Scenario& s : scenarios()) {
    const auto h = outcomes().find("HybridAStar/" + s.name);
    const auto o = outcomes().find("RRTConnect/" + s.name);
    if (h == outcomes().end() || o == outcomes().end()) continue;
    if (h->second.success && o->second.success) {
      ratios.push_back(o->second.wall_s / h->second.wall_s);
      cpu_ratios.push_back(o->second.cpu_s / h->second.cpu_s);
    } else if (h->second.success)
      ++hybrid_only;
    else if (o->second.success)
      ++ompl_only;
  }
  if (ratios.empty()) {
    std::printf("no scene solved by both planners\n");
    return 0;
  }
  auto report = [&](std::vector<double>& r, const char* clock) {
    std::sort(r.begin(), r.end());
    const std::size_t n = r.size();
    const double median = n % 2 ? r[n / 2] : 0.5 * (r[n / 2 - 1] + r[n / 2]);
    std::printf(
        "RRT-Connect / Hybrid A* planning time (%s) over %zu scenes both solve: median "
        "%.2f, min %.2f, max %.2f\n",
        clock, n, median, r.front(), r.back());
  };
  report(ratios, "wall clock");
  report(cpu_ratios, "CPU time");
  std::printf("solved (all 3 calls) by Hybrid A* only: %d, by RRT-Connect only: %d\n", hybrid_only,
              ompl_only);
  benchmark::Shutdown();
  return 0;
}
