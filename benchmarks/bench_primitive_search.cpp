// Primitive A* (the demonstration expert) on the bundled scenarios it solves quickly, and one
// behaviour-cloning epoch on its demonstrations (median over repetitions).
//   cmake -DPARKBENCH_BUILD_BENCHMARKS=ON ... && bench_primitive_search --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>

#include "parkbench/io/scenario_io.hpp"
#include "parkbench/planners/primitive_search.hpp"
#include "parkbench/rl/behaviour_cloning.hpp"
#include "parkbench/train/demonstration_search.hpp"

namespace {

std::filesystem::path scenario_file(const std::string& name) {
  return std::filesystem::path(PARKBENCH_BENCH_SCENARIO_DIR) / (name + ".json");
}

void BM_PrimitiveSearch(benchmark::State& state, const std::string& name) {
  const parkbench::EnvConfig env;
  auto world =
      std::make_shared<const parkbench::World>(parkbench::load_scenario(scenario_file(name)), env);
  parkbench::VehicleState start;
  start.pose = world->scenario().start;
  std::size_t expansions = 0, steps = 0;
  bool success = true;
  for (auto _ : state) {
    const auto r = parkbench::search_primitives(*world, env, start, 0, {}, 60.0);
    success = success && r.status == parkbench::PlanStatus::Success;
    expansions = r.expansions;
    steps = r.actions.size();
    benchmark::DoNotOptimize(r.actions.data());
  }
  state.counters["expansions"] = static_cast<double>(expansions);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["success"] = success ? 1.0 : 0.0;
}

//! One epoch of behaviour cloning (default network, h = 4) on the demonstrations of the four
//! quickly solved bundled scenarios, 8 perturbed starts each.
void BM_BehaviourCloningEpoch(benchmark::State& state) {
  const parkbench::EnvConfig env;
  std::vector<parkbench::Scenario> scenarios;
  for (const char* name : {"angled_slot", "narrow_aisle", "perpendicular_slot", "tight_corner"})
    scenarios.push_back(parkbench::load_scenario(scenario_file(name)));
  const parkbench::WorldSet worlds = parkbench::make_worlds(scenarios, env);
  parkbench::train::DemonstrationConfig demo_config;
  demo_config.extra_per_scenario = 8;
  const auto set = parkbench::train::generate_demonstrations(worlds, env, demo_config);
  const parkbench::rl::DemoSamples samples =
      parkbench::rl::replay_demonstrations(set.demos, worlds, env, {});
  parkbench::rl::NetworkConfig net;
  net.max_points = env.observation.max_points;
  parkbench::rl::PolicyNetwork network(net, 1);
  parkbench::rl::BehaviourCloningConfig bc;
  bc.epochs = 1;
  for (auto _ : state)
    benchmark::DoNotOptimize(parkbench::rl::behaviour_clone(network, samples, bc));
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(samples.size()),
                                                   benchmark::Counter::kIsIterationInvariantRate);
}

int register_all() {
  for (const char* name : {"angled_slot", "narrow_aisle", "perpendicular_slot", "tight_corner"})
    benchmark::RegisterBenchmark(("PrimitiveSearch/" + std::string(name)).c_str(),
                                 BM_PrimitiveSearch, std::string(name))
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BehaviourCloningEpoch", BM_BehaviourCloningEpoch)
      ->Unit(benchmark::kMillisecond);
  return 0;
}
const int registered = register_all();

}  // namespace

BENCHMARK_MAIN();
