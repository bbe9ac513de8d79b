// What the classic-control check added to the PPO: SB3's lin_ schedules of the learning rate
// and the clip range (PpoConfig, Ppo::update's progress_remaining) and
// the running mean / variance behind observation and reward normalisation. The JSON form of the
// schedules is tested in tests/config/test_ppo_schedule_json.cpp.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/rl/callbacks.hpp"
#include "parkbench/rl/ppo.hpp"
#include "parkbench/rl/running_mean_std.hpp"
#include "parkbench/rl/trainer.hpp"
#include "test_support.hpp"

using namespace parkbench;
using namespace parkbench::rl;

namespace {
NetworkConfig tiny_mlp() {
  NetworkConfig c;
  c.ego_dim = 3;
  c.max_points = 0;
  c.trunk_hidden = 8;
  c.action_heads = 1;
  c.action_choices = 2;
  return c;
}

//! A full buffer of random transitions with advantages computed.
RolloutBuffer random_buffer(const NetworkConfig& c, int n_steps, int n_envs, std::uint64_t seed) {
  RolloutBuffer buffer(c, n_steps, n_envs);
  Rng rng(seed);
  Observation o;
  o.ego.resize(static_cast<std::size_t>(c.ego_dim));
  for (int t = 0; t < n_steps; ++t) {
    for (int e = 0; e < n_envs; ++e) {
      for (float& v : o.ego) v = static_cast<float>(rng.uniform(-1, 1));
      buffer.set_observation(e, o);
      const int action = static_cast<int>(rng.below(2));
      buffer.set_transition(e, &action, std::log(0.5f), static_cast<float>(rng.uniform(-1, 1)),
                            static_cast<float>(rng.uniform(-1, 1)), rng.uniform() < 0.1);
    }
    buffer.advance();
  }
  const std::vector<float> last(static_cast<std::size_t>(n_envs), 0.0f);
  buffer.compute_returns_and_advantages(last.data(), 0.99, 0.95);
  return buffer;
}
}  // namespace

TEST_CASE("schedule_value: constant and SB3's linear", "[ppo][schedule]") {
  CHECK(schedule_value(Schedule::Constant, 3e-4, 0.25) == 3e-4);
  CHECK(schedule_value(Schedule::Linear, 1e-3, 1.0) == 1e-3);
  CHECK(schedule_value(Schedule::Linear, 1e-3, 0.25) == Approx(2.5e-4));
  CHECK(schedule_value(Schedule::Linear, 0.2, 0.0) == 0.0);
  PpoConfig p;
  p.clip_range = 0.2;
  p.clip_range_schedule = Schedule::Linear;
  CHECK(p.loss_params(0.5).clip_range == Approx(0.1));
  CHECK(p.loss_params().clip_range == 0.2);
}

TEST_CASE("Ppo::update follows the schedules, and constant ones ignore progress",
          "[ppo][schedule]") {
  const NetworkConfig c = tiny_mlp();
  const RolloutBuffer buffer = random_buffer(c, 8, 4, 5);
  PpoConfig config;
  config.n_steps = 8;
  config.batch_size = 16;
  config.n_epochs = 2;
  config.learning_rate = 1e-3;
  SECTION("linear") {
    config.learning_rate_schedule = Schedule::Linear;
    config.clip_range_schedule = Schedule::Linear;
    PolicyNetwork net(c, 1);
    Ppo ppo(net, config);
    Rng rng(2);
    const UpdateStats stats = ppo.update(buffer, rng, 0.25);
    CHECK(stats.learning_rate == Approx(2.5e-4));
    CHECK(stats.clip_range == Approx(0.05));
    CHECK(ppo.optimizer().config().learning_rate == Approx(2.5e-4));
    // At progress 0 the step size is 0: the parameters do not move.
    const Eigen::VectorXf before = net.parameters();
    ppo.update(buffer, rng, 0.0);
    CHECK(net.parameters() == before);
    // Out-of-range progress is clamped to [0, 1].
    CHECK(ppo.update(buffer, rng, 7.0).learning_rate == Approx(1e-3));
  }
  SECTION("constant: bit-identical whatever progress_remaining") {
    PolicyNetwork a(c, 1), b(c, 1);
    Ppo pa(a, config), pb(b, config);
    Rng ra(2), rb(2);
    const UpdateStats sa = pa.update(buffer, ra);
    const UpdateStats sb = pb.update(buffer, rb, 0.3);
    CHECK(a.parameters() == b.parameters());
    CHECK(sa.learning_rate == 1e-3);
    CHECK(sb.clip_range == 0.2);
  }
}

TEST_CASE("RunningMeanStd merges batches as SB3's", "[normalisation]") {
  RunningMeanStd rms(2);
  CHECK(rms.mean() == std::vector<double>{0.0, 0.0});
  CHECK(rms.var() == std::vector<double>{1.0, 1.0});
  CHECK(rms.count() == 1e-4);
  // Two batches; the merged moments are those of all samples together, up to the 1e-4
  // pseudo-sample at mean 0, variance 1 that SB3 starts with.
  const std::vector<double> a{1, 10, 2, 20, 3, 30};
  const std::vector<double> b{4, 40, 5, 50};
  rms.update(a.data(), 3);
  rms.update(b.data(), 2);
  const double n = 5 + 1e-4;
  const double mean0 = 15.0 / n, mean1 = 150.0 / n;
  // M2 about the merged mean: sum (x - m)^2 over the samples + 1e-4 * (1 + m^2).
  double m2_0 = 1e-4 * (1.0 + mean0 * mean0), m2_1 = 1e-4 * (1.0 + mean1 * mean1);
  for (double x : {1.0, 2.0, 3.0, 4.0, 5.0}) m2_0 += (x - mean0) * (x - mean0);
  for (double x : {10.0, 20.0, 30.0, 40.0, 50.0}) m2_1 += (x - mean1) * (x - mean1);
  CHECK(rms.count() == Approx(n));
  CHECK(rms.mean()[0] == Approx(mean0).epsilon(1e-12));
  CHECK(rms.mean()[1] == Approx(mean1).epsilon(1e-12));
  CHECK(rms.var()[0] == Approx(m2_0 / n).epsilon(1e-12));
  CHECK(rms.var()[1] == Approx(m2_1 / n).epsilon(1e-12));
  // normalize: (x - mean) / sqrt(var + 1e-8), clipped.
  const float in[2] = {3.0f, 1000.0f};
  float out[2];
  rms.normalize(in, out, 10.0);
  CHECK(out[0] == Approx((3.0 - mean0) / std::sqrt(rms.var()[0] + 1e-8)).epsilon(1e-6));
  CHECK(out[1] == 10.0f);
  rms.update(a.data(), 0);  // an empty batch changes nothing
  CHECK(rms.count() == Approx(n));
}

TEST_CASE("the parking Trainer drives the schedules with SB3's progress_remaining",
          "[ppo][schedule][trainer]") {
  const auto files = parkbench::test::json_files(parkbench::test::bundled_dir());
  REQUIRE(!files.empty());
  const Scenario scenario = load_scenario(files.front());
  TrainConfig config;
  config.num_envs = 2;
  config.num_threads = 1;
  config.ppo.n_steps = 16;
  config.ppo.batch_size = 32;
  config.ppo.n_epochs = 1;
  config.ppo.learning_rate = 1e-3;
  config.ppo.learning_rate_schedule = Schedule::Linear;
  config.checkpoint_every = 0;
  config.total_env_steps = 1000;
  Trainer trainer(config, make_worlds({scenario}, config.env));
  std::vector<TrainProgress> seen;
  trainer.train(StopAfterUpdates(3), OnUpdate([&](const TrainProgress& p) { seen.push_back(p); }));
  REQUIRE(seen.size() == 3);
  for (const TrainProgress& p : seen) {
    INFO("update " << p.update << ", " << p.env_steps << " env steps");
    const double remaining = std::max(0.0, 1.0 - static_cast<double>(p.env_steps) / 1000.0);
    CHECK(p.ppo.learning_rate == Approx(1e-3 * remaining));
    CHECK(p.ppo.clip_range == 0.2);  // constant
  }
  CHECK(seen.back().ppo.learning_rate < seen.front().ppo.learning_rate);
}
