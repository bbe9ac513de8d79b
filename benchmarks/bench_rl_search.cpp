// Policy-guided search (rl_search) beside Hybrid A*, one thread, a 1 s budget, on the sets of the
// generalisation suite (configs/suites/generalisation.json; the generated ones made here from
// the same test seeds), and the two parts of its cost: one expansion, one network call.
//   cmake -DPARKBENCH_BUILD_BENCHMARKS=ON ... && bench_rl_search --benchmark_filter=Set
//   bench_rl_search --benchmark_filter='Expansion|Forward' --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
// Each Set benchmark plans every scene of its set once per iteration; its counters are the
// set's success rate, mean / p90 / max plan time [ms] over all cases, mean expansions (Hybrid
// A*'s own, or the policy tree's), for rl_search the share that Hybrid A* found after the tree,
// and length and direction changes over the successes. scripts/tables.py rl_search makes the
// tables of docs/rl_search.md from its --benchmark_out JSON (scripts/results.sh rl_search runs
// both).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_search.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/network_io.hpp"
#include "parkbench/score/metrics.hpp"

namespace {

namespace fs = std::filesystem;
using namespace parkbench;

fs::path shared_dir() {
  if (const char* env = std::getenv("PARKBENCH_DATA"); env && *env) return env;
  return PARKBENCH_BENCH_SHARED_DIR;
}
fs::path tpcap_dir() {
  if (const char* env = std::getenv("PARKBENCH_TPCAP_DATA"); env && *env) return env;
  return fs::path(PARKBENCH_BENCH_SHARED_DIR).parent_path().parent_path() / "tpcap";
}

const char* const kSets[] = {
    "parkbench",        "gen_rear_in",      "gen_head_in",       "gen_parallel",    "gen_angled",
    "lot_rear_in_test", "lot_head_in_test", "lot_parallel_test", "lot_angled_test", "tpcap",
    "bundled"};

//! The suite's sets, loaded or generated on first use (a set whose data is missing is absent).
const std::map<std::string, std::vector<Scenario>>& sets() {
  static const std::map<std::string, std::vector<Scenario>> all = [] {
    std::map<std::string, std::vector<Scenario>> out;
    if (fs::is_directory(shared_dir())) out["parkbench"] = load_scenario_dir(shared_dir());
    const generator::GeneratorConfig config = generator::default_generator_config();
    for (const char* family : {"rear_in", "head_in", "parallel", "angled"}) {
      generator::SetRequest request;
      request.family = generator::family_from_string(family);
      request.seed = 2'000'000;
      request.n = 50;
      out[std::string("gen_") + family] = generator::generate_set(config, request).scenes;
      request.level = "real_lot";  // the suite's car parks of the test seeds
      request.n = 25;
      out[std::string("lot_") + family + "_test"] = generator::generate_set(config, request).scenes;
    }
    if (fs::is_directory(tpcap_dir())) out["tpcap"] = load_scenario_dir(tpcap_dir());
    out["bundled"] = load_scenario_dir(PARKBENCH_BENCH_SCENARIO_DIR);
    return out;
  }();
  return all;
}

const rl::Checkpoint& policy(const std::string& name) {
  static std::map<std::string, rl::Checkpoint> loaded;
  auto it = loaded.find(name);
  if (it == loaded.end())
    it = loaded
             .emplace(name, rl::load_checkpoint(fs::path(PARKBENCH_BENCH_MODELS_DIR) / name /
                                                "policy.pbck"))
             .first;
  return it->second;
}

//! Plans every scene of `set` with `planner`; `expansions` reads the planner's own count.
template <class P, class Expansions, class Fallback>
void plan_set(benchmark::State& state, const std::string& set, P& planner, Expansions expansions,
              Fallback fallback, double budget_s = 1.0) {
  const auto found = sets().find(set);
  if (found == sets().end()) {
    state.SkipWithError(("set " + set + ": its data is not on this machine").c_str());
    return;
  }
  const std::vector<Scenario>& scenes = found->second;
  PlanOptions options;
  options.time_budget_s = budget_s;
  std::vector<double> times;
  double successes = 0.0, expanded = 0.0, by_fallback = 0.0, length = 0.0, pivots = 0.0;
  for (auto _ : state) {
    times.clear();
    successes = expanded = by_fallback = length = pivots = 0.0;
    for (const Scenario& s : scenes) {
      const PlanResult r = planner.plan(s, options);
      times.push_back(r.time_s);
      if (r.status == PlanStatus::Success) {
        successes += 1.0;
        length += score::path_length(r.path);
        pivots += score::count_pivots(r.path);
      }
      expanded += static_cast<double>(expansions(planner));
      by_fallback += fallback(planner) ? 1.0 : 0.0;
      benchmark::DoNotOptimize(r.path.data());
    }
  }
  const double n = static_cast<double>(scenes.size());
  double total = 0.0;
  for (double t : times) total += t;
  std::sort(times.begin(), times.end());
  state.counters["scenes"] = n;
  state.counters["success_pct"] = 100.0 * successes / n;
  state.counters["mean_ms"] = 1e3 * total / n;
  state.counters["p90_ms"] = 1e3 * times[std::min(times.size() - 1, times.size() * 9 / 10)];
  state.counters["max_ms"] = 1e3 * times.back();
  state.counters["expansions"] = expanded / n;
  state.counters["fallback_pct"] = 100.0 * by_fallback / n;
  // Over the successes, as the paper's table.
  state.counters["length_m"] = successes > 0.0 ? length / successes : 0.0;
  state.counters["pivots"] = successes > 0.0 ? pivots / successes : 0.0;
}

void BM_SetHybridAStar(benchmark::State& state, const std::string& set) {
  HybridAStar planner;
  plan_set(
      state, set, planner, [](const HybridAStar& p) { return p.last_stats().expansions; },
      [](const HybridAStar&) { return false; });
}

//! `variant`: "default"; "tree": the policy's tree alone (no Hybrid A* after it), up to 2000
//! expansions; "uniform_tree": the same with a uniform prior (prior_weight 0), the baseline of
//! what the policy's prior saves. The two tree variants end at their expansion cap, never at a
//! deadline (a 60 s budget), so that the count compares the priors and not the machine's load.
void BM_SetRlSearch(benchmark::State& state, const std::string& set, const std::string& model,
                    const std::string& variant) {
  RlSearchConfig config;
  if (variant == "tree" || variant == "uniform_tree") {
    config.hybrid_fallback = false;
    config.max_expansions = 2000;
  }
  if (variant == "uniform_tree") config.prior_weight = 0.0;
  RlSearch planner(policy(model), config);
  plan_set(
      state, set, planner, [](const RlSearch& p) { return p.last_stats().expansions; },
      [](const RlSearch& p) { return p.last_stats().by_fallback; },
      variant == "default" ? 1.0 : 60.0);
}

//! One plan of the policy's tree alone on a bundled scene, per expansion.
void BM_Expansion(benchmark::State& state) {
  const Scenario scene =
      load_scenario(fs::path(PARKBENCH_BENCH_SCENARIO_DIR) / "narrow_aisle.json");
  RlSearchConfig config;
  config.hybrid_fallback = false;
  RlSearch planner(policy("generalist"), config);
  std::size_t expansions = 0;
  for (auto _ : state) {
    const PlanResult r = planner.plan(scene, {});
    expansions += planner.last_stats().expansions;
    benchmark::DoNotOptimize(r.path.data());
  }
  state.counters["expansions"] = benchmark::Counter(static_cast<double>(expansions));
  state.counters["per_expansion_us"] = benchmark::Counter(
      static_cast<double>(expansions), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

//! Making the planner from its config: the policy file read, checked and its network built, what
//! every parkbench.plan(scene, "rl_search") call in Python pays before it plans.
void BM_MakePlanner(benchmark::State& state) {
  RlSearchConfig config;
  config.policy = (fs::path(PARKBENCH_BENCH_MODELS_DIR) / "generalist" / "policy.pbck").string();
  for (auto _ : state) {
    RlSearch planner(config);
    benchmark::DoNotOptimize(&planner);
  }
}

//! The network on `batch` observations of a bundled scene: act() one by one (batch 1) or one
//! batched forward().
void BM_Forward(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  const rl::Checkpoint& p = policy("generalist");
  rl::PolicyNetwork network = rl::deserialize_network(p.network, "policy");
  const Scenario scene =
      load_scenario(fs::path(PARKBENCH_BENCH_SCENARIO_DIR) / "narrow_aisle.json");
  ParkingEnv env(make_worlds({scene}, p.env), p.env);
  StepResult r;
  env.reset(0, {}, r);
  rl::ObservationBatch observations;
  observations.resize(network.config(), batch);
  for (int b = 0; b < batch; ++b) observations.set(b, r.observation);
  rl::ForwardCache cache;
  rl::NetworkOutput out;
  rl::SingleOutput single;
  for (auto _ : state) {
    if (batch == 1) {
      network.act(r.observation, single);
      benchmark::DoNotOptimize(single.logits.data());
    } else {
      network.forward(observations, cache, out);
      benchmark::DoNotOptimize(out.logits.data());
    }
  }
  state.counters["per_observation_us"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * batch,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

int register_all() {
  for (const std::string set : kSets) {
    benchmark::RegisterBenchmark(("Set/hybrid_astar/" + set).c_str(), BM_SetHybridAStar, set)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    for (const char* model : {"generalist", "ppo_cl_chunk_demo"})
      for (const char* variant : {"default", "tree", "uniform_tree"}) {
        if (std::string(model) != "generalist" && std::string(variant) != "default") continue;
        benchmark::RegisterBenchmark(
            ("Set/rl_search_" + std::string(model) + "_" + variant + "/" + set).c_str(),
            BM_SetRlSearch, set, std::string(model), std::string(variant))
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1);
      }
  }
  benchmark::RegisterBenchmark("Expansion", BM_Expansion)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("MakePlanner", BM_MakePlanner)->Unit(benchmark::kMillisecond);
  for (int batch : {1, 4, 16})
    benchmark::RegisterBenchmark("Forward", BM_Forward)->Arg(batch)->Unit(benchmark::kMicrosecond);
  return 0;
}
const int registered = register_all();

}  // namespace

BENCHMARK_MAIN();
