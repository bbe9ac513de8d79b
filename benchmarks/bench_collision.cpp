// Collision queries per second, single-threaded, on the 51 real ParkBench scenes: the grid index
// (CollisionChecker::collides) against the Boost brute force. Poses come from a fixed random set
// shaped like what the env sees: mostly along and around the start-to-target path, some spread
// over the scene. After the per-scene runs it prints the median and spread over the scenes.
//
//   cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPARKBENCH_BUILD_BENCHMARKS=ON
//   cmake --build build --target bench_collision && ./build/bin/bench_collision
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/collision_brute_force.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/io/scenario_io.hpp"

namespace {

using namespace parkbench;

constexpr std::size_t kPosesPerScene = 4096;  // a power of two, cycled with a mask

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("PARKBENCH_DATA"); env && *env) return env;
  return PARKBENCH_BENCH_SHARED_DIR;
}

//! 80 %: on the straight start-target path plus N(0, 1.5 m) per axis, heading between the two
//! plus N(0, 0.5 rad); 20 %: uniform within 15 m of the target, any heading.
std::vector<Pose> sample_poses(const Scenario& scene, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Pose> poses(kPosesPerScene);
  for (Pose& pose : poses) {
    if (rng.uniform() < 0.8) {
      const double t = rng.uniform();
      const double heading = scene.start.heading_rad +
                             t * angle_diff(scene.target.heading_rad, scene.start.heading_rad);
      pose = {scene.start.x + t * (scene.target.x - scene.start.x) + 1.5 * rng.normal(),
              scene.start.y + t * (scene.target.y - scene.start.y) + 1.5 * rng.normal(),
              normalize_angle(heading + 0.5 * rng.normal())};
    } else {
      pose = {scene.target.x + rng.uniform(-15.0, 15.0), scene.target.y + rng.uniform(-15.0, 15.0),
              rng.uniform(-kPi, kPi)};
    }
  }
  return poses;
}

struct SceneCase {
  std::string name;
  CollisionChecker checker;
  std::vector<Pose> poses;
  std::vector<Pose> free_poses;  //!< the collision-free ones, repeated up to kPosesPerScene
  double hit_fraction{0.0};
};

std::vector<SceneCase>& cases() {
  static std::vector<SceneCase> all;
  return all;
}

void bm_collides(benchmark::State& state, const SceneCase* scene) {
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scene->checker.collides(scene->poses[k & (kPosesPerScene - 1)]));
    ++k;
  }
  state.counters["qps"] = benchmark::Counter(static_cast<double>(k), benchmark::Counter::kIsRate);
  state.counters["hit"] = scene->hit_fraction;
}

//! The costly case: a free pose must examine every candidate near it.
void bm_collides_free(benchmark::State& state, const SceneCase* scene) {
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scene->checker.collides(scene->free_poses[k & (kPosesPerScene - 1)]));
    ++k;
  }
  state.counters["qps"] = benchmark::Counter(static_cast<double>(k), benchmark::Counter::kIsRate);
}

void bm_brute_force(benchmark::State& state, const SceneCase* scene) {
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        scene->checker.collides_brute_force(scene->poses[k & (kPosesPerScene - 1)]));
    ++k;
  }
  state.counters["qps"] = benchmark::Counter(static_cast<double>(k), benchmark::Counter::kIsRate);
}

//! Console output as usual, plus the queries/s of every run kept per benchmark family.
class SummaryReporter : public benchmark::ConsoleReporter {
public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.error_occurred) continue;
      const auto it = run.counters.find("qps");
      if (it == run.counters.end()) continue;
      const std::string family =
          run.run_name.function_name.substr(0, run.run_name.function_name.find('/'));
      qps_[family].push_back(it->second.value);
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void print_summary() const {
    std::printf("\nqueries/s over scenes (single thread):\n");
    std::map<std::string, double> medians;
    for (const auto& [family, values] : qps_) {
      std::vector<double> v = values;
      std::sort(v.begin(), v.end());
      auto quantile = [&](double q) {
        return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
      };
      medians[family] = quantile(0.5);
      std::printf(
          "  %-12s scenes %3zu  median %12.0f  min %12.0f  p25 %12.0f  p75 %12.0f  max %12.0f\n",
          family.c_str(), v.size(), quantile(0.5), v.front(), quantile(0.25), quantile(0.75),
          v.back());
    }
    if (medians.count("collides") && medians.count("brute_force"))
      std::printf("  median speed-up of the grid over brute force: %.0fx\n",
                  medians["collides"] / medians["brute_force"]);
  }

private:
  std::map<std::string, std::vector<double>> qps_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const auto scenes = load_scenario_dir(data_dir());
  auto& all = cases();
  all.reserve(scenes.size());
  std::uint64_t seed = 20261214;
  for (const Scenario& scene : scenes) {
    SceneCase c{
        scene.name, CollisionChecker(scene, VehicleParams{}), sample_poses(scene, seed++), {}, 0.0};
    std::size_t hits = 0;
    for (const Pose& pose : c.poses) {
      if (c.checker.collides(pose))
        ++hits;
      else
        c.free_poses.push_back(pose);
    }
    if (c.free_poses.empty()) c.free_poses.push_back(scene.target);
    for (std::size_t k = 0; c.free_poses.size() < kPosesPerScene; ++k)
      c.free_poses.push_back(c.free_poses[k]);
    c.hit_fraction = static_cast<double>(hits) / static_cast<double>(c.poses.size());
    all.push_back(std::move(c));
  }
  for (const SceneCase& c : all)
    benchmark::RegisterBenchmark(("collides/" + c.name).c_str(), bm_collides, &c)->MinTime(0.1);
  for (const SceneCase& c : all)
    benchmark::RegisterBenchmark(("collides_free/" + c.name).c_str(), bm_collides_free, &c)
        ->MinTime(0.1);
  for (const SceneCase& c : all)
    benchmark::RegisterBenchmark(("brute_force/" + c.name).c_str(), bm_brute_force, &c)
        ->MinTime(0.05);
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_summary();
  benchmark::Shutdown();
  return 0;
}
