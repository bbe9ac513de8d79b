// Reeds-Shepp throughput: shortest_path queries per second on random pose pairs (the cost of one
// Hybrid A* analytic expansion before its collision check), plus all_paths and interpolation.
// Run: build/bin/bench_reeds_shepp --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <vector>

#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/core/rng.hpp"

namespace {

using parkbench::Pose;

struct Query {
  Pose start, goal;
};

//! Fixed pairs within a parking-sized area (+-15 m, any heading), the same on every run.
const std::vector<Query>& queries() {
  static const std::vector<Query> pairs = [] {
    parkbench::Rng rng(42);
    std::vector<Query> out(4096);
    for (Query& q : out) {
      q.start = {rng.uniform(-15, 15), rng.uniform(-15, 15),
                 rng.uniform(-parkbench::kPi, parkbench::kPi)};
      q.goal = {rng.uniform(-15, 15), rng.uniform(-15, 15),
                rng.uniform(-parkbench::kPi, parkbench::kPi)};
    }
    return out;
  }();
  return pairs;
}

constexpr double kRadius = 4.8;  // about the default vehicle's minimum turning radius [m]

void BM_ShortestPath(benchmark::State& state) {
  const auto& qs = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = qs[i++ % qs.size()];
    benchmark::DoNotOptimize(parkbench::rs::shortest_path(q.start, q.goal, kRadius));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_ShortestPath);

void BM_AllPaths(benchmark::State& state) {
  const auto& qs = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = qs[i++ % qs.size()];
    benchmark::DoNotOptimize(parkbench::rs::all_paths(q.start, q.goal, kRadius));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_AllPaths);

void BM_Interpolate10cm(benchmark::State& state) {
  const auto& qs = queries();
  std::vector<parkbench::rs::Path> paths;
  for (const Query& q : qs)
    paths.push_back(*parkbench::rs::shortest_path(q.start, q.goal, kRadius));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % qs.size();
    benchmark::DoNotOptimize(parkbench::rs::interpolate(paths[k], qs[k].start, kRadius, 0.1, 3.0));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_Interpolate10cm);

}  // namespace

BENCHMARK_MAIN();
