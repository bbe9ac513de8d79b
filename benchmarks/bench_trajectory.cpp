// The cost of turning a plan into a drive: smoothing (with its collision checks), timing, and the
// closed-loop simulation, on Hybrid A*'s plans of the bundled scenes (median over repetitions).
//   cmake -DPARKBENCH_BUILD_BENCHMARKS=ON ... && bench_trajectory --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "parkbench/io/scenario_io.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/trajectory/tracker.hpp"
#include "parkbench/trajectory/trajectory.hpp"

namespace {

struct Planned {
  parkbench::Scenario scene;
  parkbench::PlanResult plan;
};

Planned planned(const std::string& name) {
  Planned p;
  p.scene =
      parkbench::load_scenario(std::string(PARKBENCH_BENCH_SCENARIO_DIR) + "/" + name + ".json");
  p.plan = parkbench::HybridAStar(parkbench::HybridAStarConfig{}).plan(p.scene, {});
  return p;
}

void BM_SmoothPath(benchmark::State& state, const std::string& name) {
  const Planned p = planned(name);
  for (auto _ : state) {
    const auto smoothed = parkbench::trajectory::smooth_path(p.plan.path, p.scene, {});
    benchmark::DoNotOptimize(smoothed.segments.data());
  }
}

void BM_MakeTrajectory(benchmark::State& state, const std::string& name) {
  const Planned p = planned(name);
  const auto smoothed = parkbench::trajectory::smooth_path(p.plan.path, p.scene, {});
  for (auto _ : state) {
    const auto t = parkbench::trajectory::make_trajectory(smoothed, {});
    benchmark::DoNotOptimize(t.points.data());
  }
}

void BM_Track(benchmark::State& state, const std::string& name) {
  const Planned p = planned(name);
  const auto t = parkbench::trajectory::make_trajectory(
      parkbench::trajectory::smooth_path(p.plan.path, p.scene, {}), {});
  for (auto _ : state) {
    const auto r = parkbench::trajectory::track(t, {});
    benchmark::DoNotOptimize(r.driven.data());
  }
  state.counters["drive_s"] = t.duration_s();
}

}  // namespace

BENCHMARK_CAPTURE(BM_SmoothPath, perpendicular_slot, std::string("perpendicular_slot"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SmoothPath, dead_end_corridor, std::string("dead_end_corridor"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MakeTrajectory, perpendicular_slot, std::string("perpendicular_slot"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Track, perpendicular_slot, std::string("perpendicular_slot"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Track, dead_end_corridor, std::string("dead_end_corridor"))
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
