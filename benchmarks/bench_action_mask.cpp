// The cost of the action mask per decision: one h = 4 chunk of ParkingEnv under ActionChunking,
// chosen uniformly among the allowed choices head by head (Environment::choose_masked_action) and
// stepped, against the unmasked step of a uniformly random chunk. Real ParkBench scenes (else the
// bundled ones), auto-reset on termination or truncation. The argument is the mask:
//   0 = off (the unmasked step), 1 = exact, 2 = look-ahead, 3 = exact with the mask features in
//   the observation.
// Run (compare the kinds within one run; report medians):
//   build-bench/bin/bench_action_mask --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>

#include "bench_support.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/parking_env.hpp"

namespace {

using namespace parkbench;

EnvConfig config_for(std::int64_t kind) {
  EnvConfig config;
  config.action_mask = kind == 0   ? ActionMaskKind::Off
                       : kind == 2 ? ActionMaskKind::Lookahead
                                   : ActionMaskKind::Exact;
  config.observation.action_mask_features = kind == 3;
  return config;
}

const char* label(std::int64_t kind) {
  switch (kind) {
    case 0:
      return "off";
    case 1:
      return "exact";
    case 2:
      return "lookahead";
    default:
      return "exact+features";
  }
}

void BM_MaskedDecision(benchmark::State& state) {
  const EnvConfig config = config_for(state.range(0));
  ActionChunking env(std::make_unique<ParkingEnv>(
      make_worlds(load_scenario_dir(bench::data_dir()), config), config));
  const ActionSpace space = env.action_space();
  Rng rng(4242);
  StepResult out;
  env.reset(4242, {}, out);
  int action[64];
  std::uint8_t masks[64 * 8];
  std::int64_t episodes = 0, primitives = 0;
  for (auto _ : state) {
    if (env.masks_actions()) {
      env.choose_masked_action(
          [&](int, const std::uint8_t* mask) {
            int allowed = 0;
            for (int j = 0; j < space.choices; ++j) allowed += mask[j];
            int pick = static_cast<int>(rng.below(static_cast<std::uint64_t>(allowed)));
            for (int j = 0; j < space.choices; ++j)
              if (mask[j] && pick-- == 0) return j;
            return 0;
          },
          0, action, masks);
    } else {
      for (int k = 0; k < space.heads; ++k)
        action[k] = static_cast<int>(rng.below(static_cast<std::uint64_t>(space.choices)));
    }
    env.step(action, out);
    primitives += out.info.primitive_steps;
    if (out.terminated || out.truncated) {
      env.reset(std::nullopt, {}, out);
      ++episodes;
    }
    benchmark::DoNotOptimize(out.reward);
  }
  state.SetLabel(label(state.range(0)));
  state.SetItemsProcessed(state.iterations());
  state.counters["decisions_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["primitives_per_decision"] =
      static_cast<double>(primitives) / static_cast<double>(state.iterations());
  state.counters["episodes"] = static_cast<double>(episodes);
}
BENCHMARK(BM_MaskedDecision)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->MinTime(1.0);

//! The mask of one state alone (allowed_primitives), for attribution.
void BM_AllowedPrimitives(benchmark::State& state) {
  const EnvConfig config = config_for(state.range(0));
  ParkingEnv env(make_worlds(load_scenario_dir(bench::data_dir()), config), config);
  Rng rng(99);
  StepResult out;
  env.reset(99, {}, out);
  std::int64_t t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(allowed_primitives(env, env.lookahead_state(), config.action_mask));
    if (++t % 16 == 0) {  // move on now and then, through the reachable states
      int primitive = static_cast<int>(rng.below(kNumPrimitives));
      env.step(&primitive, out);
      if (out.terminated || out.truncated) env.reset(std::nullopt, {}, out);
    }
  }
  state.SetLabel(label(state.range(0)));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AllowedPrimitives)->Arg(1)->Arg(2)->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
