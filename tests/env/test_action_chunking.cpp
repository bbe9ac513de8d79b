// ActionChunking (paper section 3.5, Algorithm 1): reward summing, early stop at termination and
// truncation, both chunk modes, nested wrappers, and equivalence with h plain ParkingEnv steps.
#include <catch2/catch.hpp>
#include <memory>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {

//! 1-D counter: action a moves the position by (a - 1) * step_sign; reward = 10^(steps-1) so
//! that a sum reveals exactly which steps ran. Terminates at |position| >= goal, truncates at
//! max_steps. Records every action it executed.
class CounterEnv final : public Environment {
public:
  explicit CounterEnv(int heads = 1, int goal = 3, int max_steps = 100)
      : heads_(heads), goal_(goal), max_steps_(max_steps) {}
  ObservationSpace observation_space() const override { return {1, 0, 2}; }
  ActionSpace action_space() const override { return {heads_, 3}; }
  using Environment::reset;
  using Environment::step;
  void reset(std::optional<std::uint64_t>, const ResetOptions&, StepResult& out) override {
    position_ = 0;
    steps_ = 0;
    out = StepResult{};
    out.observation.ego.assign(1, 0.0f);
  }
  void step(const int* action, StepResult& out) override {
    int delta = 0;
    for (int h = 0; h < heads_; ++h) {
      delta += action[h] - 1;
      executed.push_back(action[h]);
    }
    position_ += delta;
    ++steps_;
    out.reward = reward_of(steps_);
    out.terminated = std::abs(position_) >= goal_;
    out.truncated = !out.terminated && steps_ >= max_steps_;
    out.observation.ego[0] = static_cast<float>(position_);
    out.info.steps = steps_;
    out.info.primitive_steps = 1;
    out.info.direction_change = delta < 0;
    out.info.idle = delta == 0;
    out.info.outcome = out.terminated  ? Outcome::Goal
                       : out.truncated ? Outcome::Truncated
                                       : Outcome::Running;
  }
  static double reward_of(int step) {
    double r = 1.0;
    for (int i = 1; i < step; ++i) r *= 10.0;
    return r;
  }
  std::vector<int> executed;

private:
  int heads_, goal_, max_steps_;
  int position_{0};
  int steps_{0};
};

ActionChunking wrap(std::unique_ptr<CounterEnv> env, int h, ChunkMode mode,
                    CounterEnv** raw = nullptr) {
  if (raw) *raw = env.get();
  return ActionChunking(std::move(env), ActionChunkingConfig{h, mode});
}

}  // namespace

TEST_CASE("Sequence mode: action space, summed rewards, last observation", "[chunking]") {
  CounterEnv* inner = nullptr;
  ActionChunking env = wrap(std::make_unique<CounterEnv>(1, 100), 4, ChunkMode::Sequence, &inner);
  CHECK(env.action_space().heads == 4);
  CHECK(env.action_space().choices == 3);
  CHECK(env.observation_space().ego_dim == 1);
  StepResult out;
  env.reset(std::nullopt, {}, out);
  const int actions[4] = {2, 2, 0, 1};
  env.step(actions, out);
  CHECK(inner->executed == std::vector<int>{2, 2, 0, 1});
  CHECK(out.reward == 1111.0);  // 1 + 10 + 100 + 1000: all four steps ran
  CHECK(out.info.primitive_steps == 4);
  CHECK(out.info.steps == 4);
  CHECK(out.observation.ego[0] == 1.0f);  // +1 +1 -1 0
  CHECK(out.info.direction_change);       // the third primitive reversed
  CHECK(out.info.idle);                   // the fourth did nothing
  CHECK_FALSE(out.terminated);
  env.step(actions, out);
  CHECK(out.reward == 11110000.0);  // steps 5..8
  CHECK(out.info.steps == 8);
}

TEST_CASE("Chunk stops at termination: the rest of the chunk is not executed", "[chunking]") {
  CounterEnv* inner = nullptr;
  ActionChunking env = wrap(std::make_unique<CounterEnv>(1, 2), 4, ChunkMode::Sequence, &inner);
  StepResult out;
  env.reset(std::nullopt, {}, out);
  const int actions[4] = {2, 2, 2, 2};
  env.step(actions, out);
  CHECK(out.terminated);
  CHECK_FALSE(out.truncated);
  CHECK(out.info.primitive_steps == 2);
  CHECK(inner->executed.size() == 2);
  CHECK(out.reward == 11.0);
  CHECK(out.observation.ego[0] == 2.0f);
  CHECK(out.info.outcome == Outcome::Goal);
  CHECK_FALSE(out.info.direction_change);
}

TEST_CASE("Chunk stops at truncation", "[chunking]") {
  CounterEnv* inner = nullptr;
  ActionChunking env =
      wrap(std::make_unique<CounterEnv>(1, 100, 6), 4, ChunkMode::Sequence, &inner);
  StepResult out;
  env.reset(std::nullopt, {}, out);
  const int actions[4] = {1, 1, 1, 1};
  env.step(actions, out);
  CHECK(out.info.primitive_steps == 4);
  env.step(actions, out);
  CHECK(out.truncated);
  CHECK_FALSE(out.terminated);
  CHECK(out.info.primitive_steps == 2);
  CHECK(out.reward == 110000.0);  // steps 5 and 6
  CHECK(inner->executed.size() == 6);
}

TEST_CASE("Repeat mode: one action executed h times", "[chunking]") {
  CounterEnv* inner = nullptr;
  ActionChunking env = wrap(std::make_unique<CounterEnv>(1, 100), 3, ChunkMode::Repeat, &inner);
  CHECK(env.action_space().heads == 1);
  CHECK(env.action_space().choices == 3);
  StepResult out;
  env.reset(std::nullopt, {}, out);
  const int action = 0;
  env.step(&action, out);
  CHECK(inner->executed == std::vector<int>{0, 0, 0});
  CHECK(out.observation.ego[0] == -3.0f);
  CHECK(out.reward == 111.0);
  CHECK(out.info.primitive_steps == 3);
}

TEST_CASE("Multi-head inner env and nested wrappers", "[chunking]") {
  SECTION("sequence over a 2-head env strides by 2") {
    CounterEnv* inner = nullptr;
    ActionChunking env = wrap(std::make_unique<CounterEnv>(2, 100), 3, ChunkMode::Sequence, &inner);
    CHECK(env.action_space().heads == 6);
    StepResult out;
    env.reset(std::nullopt, {}, out);
    const int actions[6] = {2, 1, 0, 0, 2, 2};
    env.step(actions, out);
    CHECK(inner->executed == std::vector<int>{2, 1, 0, 0, 2, 2});
    CHECK(out.observation.ego[0] == 1.0f);  // +1, -2, +2
  }
  SECTION("repeat of sequence: primitive_steps add up") {
    auto counter = std::make_unique<CounterEnv>(1, 100);
    CounterEnv* inner = counter.get();
    auto seq = std::make_unique<ActionChunking>(std::move(counter),
                                                ActionChunkingConfig{2, ChunkMode::Sequence});
    ActionChunking env(std::move(seq), {3, ChunkMode::Repeat});
    CHECK(env.action_space().heads == 2);
    StepResult out;
    env.reset(std::nullopt, {}, out);
    const int actions[2] = {2, 0};
    env.step(actions, out);
    CHECK(inner->executed == std::vector<int>{2, 0, 2, 0, 2, 0});
    CHECK(out.info.primitive_steps == 6);
    CHECK(out.reward == 111111.0);
  }
}

TEST_CASE("Config and construction errors name the field and value", "[chunking][config]") {
  CHECK_THROWS_WITH((ActionChunkingConfig{0, ChunkMode::Sequence}.validate()),
                    Catch::Contains("ActionChunkingConfig.horizon = 0"));
  CHECK_THROWS_WITH((ActionChunkingConfig{65, ChunkMode::Repeat}.validate()),
                    Catch::Contains("horizon = 65"));
  CHECK_THROWS_WITH(ActionChunking(nullptr), Catch::Contains("null"));
  CHECK_THROWS_AS(ActionChunking(std::make_unique<CounterEnv>(), {-1, ChunkMode::Repeat}), Error);
  CHECK(std::string(to_string(ChunkMode::Sequence)) == "sequence");
  CHECK(std::string(to_string(ChunkMode::Repeat)) == "repeat");
}

TEST_CASE("On ParkingEnv: one chunk equals h plain steps, bit for bit", "[chunking][data]") {
  const auto files = test::real_scene_files();
  REQUIRE(files.size() >= 3);
  std::vector<Scenario> scenes;
  for (std::size_t i = 0; i < 3; ++i) scenes.push_back(load_scenario(files[i * 17 % files.size()]));
  const EnvConfig config;
  const WorldSet worlds = make_worlds(scenes, config);
  ParkingEnv plain(worlds, config);
  ActionChunking chunked(std::make_unique<ParkingEnv>(worlds, config), {4, ChunkMode::Sequence});
  REQUIRE(chunked.action_space().heads == 4);
  REQUIRE(chunked.action_space().choices == 8);

  const std::uint64_t seed = 1234;
  INFO("seed " << seed);
  Rng rng(seed);
  StepResult a, b;
  plain.reset(seed, {}, a);
  chunked.reset(seed, {}, b);
  REQUIRE(a.observation.ego == b.observation.ego);
  int episodes = 0;
  for (int t = 0; t < 400 && episodes < 5; ++t) {
    int actions[4];
    for (int& x : actions) x = static_cast<int>(rng.below(8));
    chunked.step(actions, b);
    double sum = 0.0;
    int executed = 0;
    for (int k = 0; k < 4; ++k) {
      plain.step(&actions[k], a);
      sum += a.reward;
      ++executed;
      if (a.terminated || a.truncated) break;
    }
    REQUIRE(b.reward == sum);
    REQUIRE(b.info.primitive_steps == executed);
    REQUIRE(b.terminated == a.terminated);
    REQUIRE(b.truncated == a.truncated);
    REQUIRE(b.info.steps == a.info.steps);
    REQUIRE(b.info.path_length_m == a.info.path_length_m);
    REQUIRE(b.observation.ego == a.observation.ego);
    REQUIRE(b.observation.points == a.observation.points);
    REQUIRE(b.observation.mask == a.observation.mask);
    if (a.terminated || a.truncated) {
      ++episodes;
      plain.reset(std::nullopt, {}, a);
      chunked.reset(std::nullopt, {}, b);
      REQUIRE(a.observation.ego == b.observation.ego);
    }
  }
  auto* inner = dynamic_cast<ParkingEnv*>(&chunked.inner());
  REQUIRE(inner != nullptr);
  CHECK(inner->state().pose.x == plain.state().pose.x);
}

TEST_CASE("ParkingEnv::step_unobserved: same step, observation only when the episode ends",
          "[chunking][data]") {
  const auto files = test::real_scene_files();
  REQUIRE(!files.empty());
  const EnvConfig config;
  const WorldSet worlds = make_worlds({load_scenario(files.front())}, config);
  ParkingEnv observed(worlds, config), unobserved(worlds, config);
  StepResult a, b;
  observed.reset(std::uint64_t{5}, {}, a);
  unobserved.reset(std::uint64_t{5}, {}, b);
  const std::vector<float> stale = b.observation.points;
  Rng rng(8);
  bool ended = false;
  for (int t = 0; t < 2000 && !ended; ++t) {
    const int action = static_cast<int>(rng.below(8));
    observed.step(&action, a);
    unobserved.step_unobserved(&action, b);
    REQUIRE(b.reward == a.reward);
    REQUIRE(b.info.steps == a.info.steps);
    REQUIRE(unobserved.state().pose.x == observed.state().pose.x);
    ended = a.terminated || a.truncated;
    REQUIRE((b.terminated || b.truncated) == ended);
    if (ended) {
      REQUIRE(b.observation.points == a.observation.points);  // built at the end
    } else {
      REQUIRE(b.observation.points == stale);  // left alone before
    }
  }
  CHECK(ended);
}
