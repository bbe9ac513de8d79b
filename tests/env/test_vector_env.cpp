// VectorEnv and ThreadPool: same-step auto-reset semantics, seeding, episode statistics, batched
// views, bit-identical streams across thread counts, and no allocation per step.
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>
#include <vector>

#include "allocation_counter.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/env/thread_pool.hpp"
#include "parkbench/env/vector_env.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {

//! Random walk with its own RNG: random start, noisy moves, random rewards, episodes of random
//! length. ego = {position, steps}, one "point" = {reward, index}.
class WalkEnv final : public Environment {
public:
  explicit WalkEnv(int index) : index_(index) {}
  ObservationSpace observation_space() const override { return {2, 1, 2}; }
  ActionSpace action_space() const override { return {2, 3}; }
  using Environment::reset;
  using Environment::step;
  void reset(std::optional<std::uint64_t> seed, const ResetOptions&, StepResult& out) override {
    if (seed) rng_.reseed(*seed);
    position_ = rng_.uniform(-1.0, 1.0);
    steps_ = 0;
    out.observation.ego.assign(2, 0.0f);
    out.observation.points.assign(2, 0.0f);
    out.observation.mask.assign(1, 1.0f);
    out.reward = 0.0;
    out.terminated = out.truncated = false;
    out.info = StepInfo{};
    write(out);
  }
  void step(const int* action, StepResult& out) override {
    position_ += (action[0] - 1) * 0.5 + (action[1] - 1) * 0.25 + rng_.normal() * 0.3;
    ++steps_;
    out.reward = rng_.uniform();
    out.terminated = std::abs(position_) > 3.0;
    out.truncated = !out.terminated && steps_ >= 40;
    out.info.steps = steps_;
    out.info.primitive_steps = 2;
    out.info.pivots = steps_ / 3;
    out.info.path_length_m = 0.1 * steps_;
    out.info.outcome = out.terminated  ? (position_ > 0 ? Outcome::Goal : Outcome::Collision)
                       : out.truncated ? Outcome::Truncated
                                       : Outcome::Running;
    write(out);
  }

private:
  void write(StepResult& out) const {
    out.observation.ego[0] = static_cast<float>(position_);
    out.observation.ego[1] = static_cast<float>(steps_);
    out.observation.points[0] = static_cast<float>(out.reward);
    out.observation.points[1] = static_cast<float>(index_);
  }
  int index_;
  Rng rng_{0};
  double position_{0.0};
  int steps_{0};
};

//! Deterministic: env i's episodes last exactly 2 + i steps; ego = {steps, episode}.
class FixedLengthEnv final : public Environment {
public:
  explicit FixedLengthEnv(int index) : length_(2 + index) {}
  ObservationSpace observation_space() const override { return {2, 0, 2}; }
  ActionSpace action_space() const override { return {1, 8}; }
  using Environment::reset;
  using Environment::step;
  void reset(std::optional<std::uint64_t>, const ResetOptions&, StepResult& out) override {
    ++episode_;
    steps_ = 0;
    out = StepResult{};
    out.observation.ego = {0.0f, static_cast<float>(episode_)};
    out.info.steps = 0;
  }
  void step(const int* action, StepResult& out) override {
    ++steps_;
    out.reward = static_cast<double>(*action) + 0.5;
    out.terminated = steps_ == length_;
    out.observation.ego[0] = static_cast<float>(steps_);
    out.info.steps = steps_;
    out.info.primitive_steps = 1;
    out.info.outcome = out.terminated ? Outcome::Goal : Outcome::Running;
  }

private:
  int length_;
  int steps_{0};
  int episode_{0};
};

struct Stream {
  std::vector<float> values;
  std::vector<double> rewards;
  std::vector<int> flags;
  std::vector<double> returns;
};

Stream run_walk(int num_envs, int threads, std::uint64_t seed, int steps) {
  VectorEnv venv([](int i) { return std::make_unique<WalkEnv>(i); }, {num_envs, threads});
  Stream s;
  venv.set_episode_callback([&](const EpisodeStats& stats, const StepInfo&) {
    s.returns.push_back(stats.episode_return);
    s.flags.push_back(stats.env_index * 1000 + stats.length);
  });
  venv.reset(seed);
  Rng actions_rng(seed + 1);
  std::vector<int> actions(static_cast<std::size_t>(num_envs * 2));
  std::vector<float> ego(static_cast<std::size_t>(num_envs * 2));
  for (int t = 0; t < steps; ++t) {
    for (int& a : actions) a = static_cast<int>(actions_rng.below(3));
    venv.step(actions.data());
    venv.gather_observations(ego.data(), nullptr, nullptr);
    s.values.insert(s.values.end(), ego.begin(), ego.end());
    for (int i = 0; i < num_envs; ++i) {
      s.rewards.push_back(venv.rewards()[i]);
      s.flags.push_back(venv.terminated()[i] * 2 + venv.truncated()[i]);
      if (venv.done(i)) {
        const auto& f = venv.final_observation(i).ego;
        s.values.insert(s.values.end(), f.begin(), f.end());
      }
    }
  }
  return s;
}

}  // namespace

TEST_CASE("ThreadPool runs every index exactly once and rethrows", "[vector_env][pool]") {
  for (int threads : {1, 2, 3, 5}) {
    ThreadPool pool(threads);
    CHECK(pool.num_threads() == threads);
    for (int n : {0, 1, 7, 100}) {
      std::vector<int> hits(static_cast<std::size_t>(n), 0);
      auto body = [&](int i) { ++hits[static_cast<std::size_t>(i)]; };
      for (int rep = 0; rep < 20; ++rep) pool.parallel_for(n, body);
      for (int h : hits) REQUIRE(h == 20);
    }
    auto thrower = [](int i) {
      if (i == 3) throw std::runtime_error("boom 3");
    };
    CHECK_THROWS_WITH(pool.parallel_for(10, thrower), "boom 3");
    int count = 0;  // still usable after an exception
    auto counter = [&](int) { ++count; };
    pool.parallel_for(1, counter);
    CHECK(count == 1);
  }
  CHECK_THROWS_WITH(ThreadPool(0), Catch::Contains("ThreadPool.num_threads = 0"));
}

TEST_CASE("Same-step auto-reset: final slots, reset observation, ending reward", "[vector_env]") {
  VectorEnv venv([](int i) { return std::make_unique<FixedLengthEnv>(i); }, {3, 2});
  CHECK(venv.num_envs() == 3);
  CHECK(venv.num_threads() == 2);
  std::vector<EpisodeStats> finished;
  venv.set_episode_callback([&](const EpisodeStats& s, const StepInfo& info) {
    CHECK(info.steps == s.length);
    finished.push_back(s);
  });
  venv.reset(7);
  const int actions[3] = {1, 2, 3};
  // Env 0 ends every 2 steps, env 1 every 3, env 2 every 4.
  for (int t = 1; t <= 12; ++t) {
    venv.step(actions);
    for (int i = 0; i < 3; ++i) {
      const bool ends = t % (2 + i) == 0;
      INFO("t = " << t << ", env " << i);
      REQUIRE(venv.done(i) == ends);
      REQUIRE(venv.result(i).terminated == ends);
      REQUIRE(venv.rewards()[i] == actions[i] + 0.5);
      REQUIRE(venv.result(i).reward == actions[i] + 0.5);
      if (ends) {
        REQUIRE(venv.final_observation(i).ego[0] == static_cast<float>(2 + i));
        REQUIRE(venv.final_info(i).steps == 2 + i);
        REQUIRE(venv.final_info(i).outcome == Outcome::Goal);
        REQUIRE(venv.result(i).observation.ego[0] == 0.0f);  // the new episode's first
        REQUIRE(venv.result(i).observation.ego[1] == static_cast<float>(1 + t / (2 + i)));
        REQUIRE(venv.result(i).info.steps == 0);
      } else {
        REQUIRE(venv.result(i).observation.ego[0] == static_cast<float>(t % (2 + i)));
      }
    }
  }
  // 6 + 4 + 3 episodes, reported per step in env order.
  REQUIRE(finished.size() == 13);
  CHECK(venv.episodes() == 13);
  CHECK(venv.env_steps() == 36);
  // t = 2: env 0; t = 3: env 1; t = 4: envs 0 and 2, in index order.
  CHECK(finished[0].env_index == 0);
  CHECK(finished[1].env_index == 1);
  CHECK(finished[2].env_index == 0);
  CHECK(finished[3].env_index == 2);
  for (const EpisodeStats& s : finished) {
    CHECK(s.success);
    CHECK(s.length == 2 + s.env_index);
    CHECK(s.decisions == 2 + s.env_index);
    CHECK(s.episode_return == Approx((actions[s.env_index] + 0.5) * (2 + s.env_index)));
  }
}

TEST_CASE("Streams are bit-identical for 1, 2 and 3 threads", "[vector_env][determinism]") {
  const std::uint64_t seed = 424242;
  INFO("seed " << seed);
  const Stream one = run_walk(5, 1, seed, 300);
  const Stream two = run_walk(5, 2, seed, 300);
  const Stream three = run_walk(5, 3, seed, 300);
  REQUIRE(one.returns.size() > 20);  // plenty of auto-resets happened
  CHECK(one.values == two.values);
  CHECK(one.rewards == two.rewards);
  CHECK(one.flags == two.flags);
  CHECK(one.returns == two.returns);
  CHECK(one.values == three.values);
  CHECK(one.returns == three.returns);
  const Stream again = run_walk(5, 2, seed, 300);
  CHECK(again.values == two.values);
  const Stream other = run_walk(5, 2, seed + 1, 300);
  CHECK(other.values != one.values);
}

TEST_CASE("Seeds: derived per env, reset without a seed continues the streams", "[vector_env]") {
  CHECK(derive_env_seed(1, 0) != derive_env_seed(1, 1));
  CHECK(derive_env_seed(1, 0) != derive_env_seed(2, 0));
  CHECK(derive_env_seed(1, 1) != derive_env_seed(2, 0));
  CHECK(derive_env_seed(9, 3) == derive_env_seed(9, 3));

  VectorEnv venv([](int i) { return std::make_unique<WalkEnv>(i); }, {3, 1});
  venv.reset(5);
  std::vector<float> first(6), second(6), third(6);
  venv.gather_observations(first.data(), nullptr, nullptr);
  // Env i's start is WalkEnv's first draw after reseeding with derive_env_seed(5, i).
  for (int i = 0; i < 3; ++i) {
    Rng rng(derive_env_seed(5, i));
    CHECK(first[static_cast<std::size_t>(2 * i)] == static_cast<float>(rng.uniform(-1.0, 1.0)));
  }
  venv.reset();
  venv.gather_observations(second.data(), nullptr, nullptr);
  CHECK(second != first);
  venv.reset(5);
  venv.gather_observations(third.data(), nullptr, nullptr);
  CHECK(third == first);
}

TEST_CASE("first_env_index: a share of the envs seeds and reports as the whole set",
          "[vector_env]") {
  VectorEnv whole([](int i) { return std::make_unique<WalkEnv>(i); }, {4, 1});
  VectorEnvConfig share_config{2, 1};
  share_config.first_env_index = 2;
  VectorEnv share([](int i) { return std::make_unique<WalkEnv>(i + 2); }, share_config);
  whole.reset(11);
  share.reset(11);
  std::vector<float> all(8), part(4);
  whole.gather_observations(all.data(), nullptr, nullptr);
  share.gather_observations(part.data(), nullptr, nullptr);
  CHECK(std::vector<float>(all.begin() + 4, all.end()) == part);
  std::vector<int> indices;
  share.set_episode_callback(
      [&](const EpisodeStats& s, const StepInfo&) { indices.push_back(s.env_index); });
  const std::vector<int> actions(4, 1);
  for (int k = 0; k < 200; ++k) share.step(actions.data());
  REQUIRE_FALSE(indices.empty());
  for (int i : indices) CHECK((i == 2 || i == 3));
  VectorEnvConfig bad{2, 1};
  bad.first_env_index = -1;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("first_env_index = -1"));
}

TEST_CASE("gather_observations lays batches out row-major", "[vector_env]") {
  VectorEnv venv([](int i) { return std::make_unique<WalkEnv>(i); }, {4, 2});
  CHECK(venv.observation_space().ego_dim == 2);
  CHECK(venv.action_space().heads == 2);
  venv.reset(3);
  const std::vector<int> actions(8, 1);
  venv.step(actions.data());
  std::vector<float> ego(8, -9.0f), points(8, -9.0f), mask(4, -9.0f);
  venv.gather_observations(ego.data(), points.data(), mask.data());
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(i);
    CHECK(ego[2 * k] == venv.result(i).observation.ego[0]);
    CHECK(ego[2 * k + 1] == 1.0f);                      // steps
    CHECK(points[2 * k + 1] == static_cast<float>(i));  // the env's index
    CHECK(mask[k] == 1.0f);
  }
}

TEST_CASE("VectorEnv::step does not allocate", "[vector_env][alloc]") {
  if (!PARKBENCH_COUNT_ALLOCATIONS) WARN("allocation counting is off under AddressSanitizer");
  for (int threads : {1, 2}) {
    VectorEnv venv([](int i) { return std::make_unique<WalkEnv>(i); }, {4, threads});
    long episodes = 0;
    venv.set_episode_callback([&](const EpisodeStats&, const StepInfo&) { ++episodes; });
    venv.reset(11);
    std::vector<int> actions(8, 2);
    venv.step(actions.data());  // warm-up
    const long before = g_allocations.load();
    for (int t = 0; t < 500; ++t) venv.step(actions.data());
    const long allocated = g_allocations.load() - before;  // read before INFO, which allocates
    INFO("threads " << threads);
    CHECK(allocated == 0);
    CHECK(episodes > 10);
  }
}

TEST_CASE("VectorEnv set-up errors", "[vector_env][config]") {
  CHECK_THROWS_WITH((VectorEnvConfig{0, 1}.validate()),
                    Catch::Contains("VectorEnvConfig.num_envs = 0"));
  CHECK_THROWS_WITH((VectorEnvConfig{2, 0}.validate()),
                    Catch::Contains("VectorEnvConfig.num_threads = 0"));
  CHECK_THROWS_WITH(VectorEnv([](int) { return std::unique_ptr<Environment>(); }, {2, 1}),
                    Catch::Contains("null env for index 0"));
  CHECK_THROWS_WITH(VectorEnv(
                        [](int i) -> std::unique_ptr<Environment> {
                          if (i == 0) return std::make_unique<WalkEnv>(0);
                          return std::make_unique<FixedLengthEnv>(i);
                        },
                        {2, 1}),
                    Catch::Contains("env 1 has other observation/action spaces"));
  CHECK_THROWS_WITH(VectorEnv(EnvFactory{}, {2, 1}), Catch::Contains("factory is empty"));
}

TEST_CASE("VectorEnv over chunked ParkingEnvs: 1 vs 2 threads, curriculum applied",
          "[vector_env][determinism][data]") {
  const auto files = test::real_scene_files();
  REQUIRE(files.size() >= 4);
  std::vector<Scenario> scenes;
  for (std::size_t i = 0; i < 4; ++i) scenes.push_back(load_scenario(files[i * 13 % files.size()]));
  const EnvConfig config;
  const WorldSet worlds = make_worlds(scenes, config);
  auto factory = [&](int) {
    return std::make_unique<ActionChunking>(std::make_unique<ParkingEnv>(worlds, config),
                                            ActionChunkingConfig{4, ChunkMode::Sequence});
  };
  auto run = [&](int threads) {
    VectorEnv venv(factory, {4, threads});
    CurriculumScheduler curriculum;
    curriculum.restore({3, 0, 0, {}});
    curriculum.apply(venv);
    std::vector<double> out;
    venv.set_episode_callback([&](const EpisodeStats& s, const StepInfo&) {
      out.push_back(s.episode_return);
      out.push_back(s.length);
    });
    venv.reset(99);
    Rng rng(99);
    std::vector<int> actions(16);
    std::vector<float> ego(static_cast<std::size_t>(4 * venv.observation_space().ego_dim));
    for (int t = 0; t < 150; ++t) {
      for (int& a : actions) a = static_cast<int>(rng.below(8));
      venv.step(actions.data());
      venv.gather_observations(ego.data(), nullptr, nullptr);
      for (float v : ego) out.push_back(v);
      for (int i = 0; i < 4; ++i) out.push_back(venv.rewards()[i]);
    }
    out.push_back(static_cast<double>(venv.env_steps()));
    auto* parking = find_parking_env(venv.env(0));
    REQUIRE(parking != nullptr);
    return std::make_pair(out, venv.episodes());
  };
  const auto one = run(1);
  const auto two = run(2);
  CHECK(one.second > 0);
  CHECK(one.first == two.first);
}

TEST_CASE("VectorEnv with observe = false: same rewards, ends and final observations",
          "[vector_env][observe]") {
  const std::vector<Scenario> scenes = load_scenario_dir(test::bundled_dir());
  const EnvConfig config;
  const WorldSet worlds = make_worlds(scenes, config);
  auto run = [&](bool observe) {
    VectorEnvConfig vc{3, 1};
    vc.observe = observe;
    VectorEnv venv([&](int) { return std::make_unique<ParkingEnv>(worlds, config); }, vc);
    venv.reset(7);
    Rng rng(7);
    std::vector<int> actions(3);
    std::vector<double> out;
    for (int t = 0; t < 3000; ++t) {
      for (int& a : actions) a = static_cast<int>(rng.below(8));
      venv.step(actions.data());
      for (int i = 0; i < 3; ++i) {
        out.push_back(venv.rewards()[i] + 10.0 * venv.terminated()[i] + 20.0 * venv.truncated()[i]);
        if (!venv.done(i)) continue;
        // The ending observation and the reset's are built even without observe.
        for (float v : venv.final_observation(i).points) out.push_back(v);
        for (float v : venv.result(i).observation.ego) out.push_back(v);
      }
    }
    return std::make_pair(out, venv.episodes());
  };
  const auto observed = run(true);
  const auto unobserved = run(false);
  REQUIRE(observed.second > 5);
  CHECK(observed.second == unobserved.second);
  CHECK(observed.first == unobserved.first);
}

TEST_CASE("A curriculum applied to envs without a ParkingEnv names the env and itself",
          "[vector_env][curriculum]") {
  VectorEnv venv([](int i) { return std::make_unique<FixedLengthEnv>(i); }, {2, 1});
  REQUIRE_THROWS_WITH(parking_env_at(venv, 1, "Caller"),
                      "[parkbench] Caller: env 1 is neither a ParkingEnv nor a wrapper around one");
  const CurriculumScheduler scheduler{CurriculumConfig{}};
  REQUIRE_THROWS_WITH(scheduler.apply(venv),
                      "[parkbench] CurriculumScheduler::apply: env 0 is neither a ParkingEnv nor "
                      "a wrapper around one");
}
