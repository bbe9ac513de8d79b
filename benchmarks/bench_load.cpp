// Loading speed of ParkBench files: one file, and the whole 51-file folder (parse, interpolate at
// 0.1 m, outliers, target clearing). Reports median and spread over repetitions:
//   build/bin/bench_load --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>

#include "bench_support.hpp"
#include "parkbench/io/scenario_io.hpp"

namespace {

using parkbench::bench::data_dir;

void BM_LoadOneFile(benchmark::State& state) {
  spdlog::set_level(spdlog::level::err);  // the outlier warnings would flood the output
  const auto dir = data_dir();
  std::filesystem::path file;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".json" && (file.empty() || entry.path() < file))
      file = entry.path();
  std::size_t points = 0;
  for (auto _ : state) {
    const parkbench::Scenario s = parkbench::load_scenario(file);
    points = s.obstacle_points.size();
    benchmark::DoNotOptimize(points);
  }
  state.SetLabel(file.filename().string() + ", " + std::to_string(points) + " points");
}
BENCHMARK(BM_LoadOneFile)->Unit(benchmark::kMillisecond);

void BM_LoadFolder(benchmark::State& state) {
  spdlog::set_level(spdlog::level::err);
  const auto dir = data_dir();
  std::size_t count = 0;
  for (auto _ : state) {
    const auto all = parkbench::load_scenario_dir(dir);
    count = all.size();
    benchmark::DoNotOptimize(count);
  }
  state.SetLabel(dir.string() + ", " + std::to_string(count) + " files");
  state.counters["files"] = static_cast<double>(count);
}
BENCHMARK(BM_LoadFolder)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
