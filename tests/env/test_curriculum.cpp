// Curriculum (paper sections 3.2, 4.1, appendix C): every spawned start is collision-free, in
// bounds and inside its stage's ranges; spawns are deterministic; the scheduler promotes by
// hand-fed outcomes and by a fixed schedule, and its state survives a round trip.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/env/vector_env.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {

//! The scene reflected in the x axis: a slot on the other side, the same distances.
Scenario mirrored(Scenario s) {
  const auto flip = [](Pose& p) {
    p.y = -p.y;
    p.heading_rad = -p.heading_rad;
  };
  flip(s.start);
  flip(s.target);
  for (Polyline& line : s.obstacles)
    for (Point2& node : line.nodes) node.y = -node.y;
  for (Point2& point : s.obstacle_points) point.y = -point.y;
  s.name += "_mirrored";
  return s;
}

//! Every 4th real scene plus all bundled ones (shared by the tests, loaded once). Without the
//! ParkBench copy: the bundled scenes and their mirror images, so that the spawn checks still
//! see ten scenes with slots on both sides.
const WorldSet& test_worlds() {
  static const WorldSet worlds = [] {
    std::vector<Scenario> scenes;
    const auto real = test::json_files(test::shared_dir());
    for (std::size_t i = 0; i < real.size(); i += 4) scenes.push_back(load_scenario(real[i]));
    for (const auto& file : test::json_files(test::bundled_dir()))
      scenes.push_back(load_scenario(file));
    if (real.empty())
      for (std::size_t i = 0, n = scenes.size(); i < n; ++i) scenes.push_back(mirrored(scenes[i]));
    return make_worlds(scenes, EnvConfig{});
  }();
  return worlds;
}

double distance(const Pose& a, const Pose& b) { return std::hypot(a.x - b.x, a.y - b.y); }
double heading_dev_deg(const Pose& a, const Pose& b) {
  return rad_to_deg(std::abs(angle_diff(a.heading_rad, b.heading_rad)));
}

}  // namespace

TEST_CASE("Default stages follow the paper", "[curriculum]") {
  const auto stages = default_curriculum_stages();
  REQUIRE(stages.size() == 8);
  const int limits[8] = {100, 200, 400, 400, 800, 800, 800, 1000};  // appendix C
  for (std::size_t s = 0; s < 8; ++s) CHECK(stages[s].max_episode_steps == limits[s]);
  CHECK(stages[0].mode == StartMode::RolloutHeading);
  CHECK(stages[1].mode == StartMode::RolloutHeading);
  for (std::size_t s = 2; s < 7; ++s) CHECK(stages[s].mode == StartMode::SampledHeading);
  CHECK(stages[7].mode == StartMode::LoggedStart);
  for (std::size_t s = 1; s < 7; ++s) {
    CHECK(stages[s].min_distance_m >= stages[s - 1].min_distance_m);
    CHECK(stages[s].max_distance_m > stages[s - 1].max_distance_m);
  }
  CHECK(stages[6].max_heading_deg >= 90.0);
  CHECK_NOTHROW(CurriculumConfig{}.validate());
  CHECK(std::string(to_string(StartMode::SampledHeading)) == "sampled_heading");
}

TEST_CASE("Spawns are collision-free, in bounds and inside the stage ranges",
          "[curriculum][spawn][data]") {
  const WorldSet& worlds = test_worlds();
  REQUIRE(worlds.size() >= 10);
  const CurriculumConfig config;
  const std::uint64_t base_seed = 777;
  INFO("base seed " << base_seed);
  for (int stage = 1; stage <= 8; ++stage) {
    const CurriculumStage& st = config.stages[static_cast<std::size_t>(stage - 1)];
    int spawns = 0, short_of_range = 0;
    for (std::size_t w = 0; w < worlds.size(); ++w) {
      const World& world = *worlds[w];
      const Pose& target = world.scenario().target;
      for (std::uint64_t seed = 0; seed < 8; ++seed) {
        Rng rng(base_seed + 1000 * w + seed);
        SpawnInfo info;
        const VehicleState s = rollout_from_target(world, st, config.rollout, rng, &info);
        INFO("stage " << stage << ", scene " << world.scenario().name << ", seed " << seed);
        REQUIRE(s.steer_rad == 0.0);
        REQUIRE(is_finite(s.pose));
        if (st.mode == StartMode::LoggedStart) {
          REQUIRE(s.pose.x == world.scenario().start.x);
          REQUIRE(s.pose.heading_rad == world.scenario().start.heading_rad);
          continue;
        }
        ++spawns;
        REQUIRE_FALSE(world.checker().collides(s.pose));
        REQUIRE(world.bounds().contains({s.pose.x, s.pose.y}));
        const double d = distance(s.pose, target);
        REQUIRE(d == Approx(info.distance_m));
        REQUIRE(d <= st.max_distance_m + 1e-9);
        if (!info.fallback) REQUIRE(d >= st.min_distance_m);
        if (d < st.min_distance_m) ++short_of_range;
        if (!info.heading_kept || st.mode == StartMode::RolloutHeading)
          REQUIRE(heading_dev_deg(s.pose, target) <= st.max_heading_deg + 1e-9);
      }
    }
    // A few scenes are too tight to leave far (e.g. an obstacle 2.6 m ahead of the slot): the
    // closest reachable pose is used there, but that must stay the exception.
    INFO("stage " << stage << ": " << short_of_range << " of " << spawns << " short of range");
    if (st.mode != StartMode::LoggedStart) CHECK(short_of_range <= spawns / 6);
  }
}

TEST_CASE("Same seed, same spawns, and another seed, other spawns",
          "[curriculum][spawn][determinism]") {
  const World& world = *test_worlds()[1];
  const CurriculumConfig config;
  for (int stage = 1; stage <= 7; ++stage) {
    const auto& st = config.stages[static_cast<std::size_t>(stage - 1)];
    Rng a(5), b(5), c(6);
    for (int k = 0; k < 5; ++k) {
      const VehicleState x = rollout_from_target(world, st, config.rollout, a);
      const VehicleState y = rollout_from_target(world, st, config.rollout, b);
      const VehicleState z = rollout_from_target(world, st, config.rollout, c);
      REQUIRE(x.pose.x == y.pose.x);
      REQUIRE(x.pose.y == y.pose.y);
      REQUIRE(x.pose.heading_rad == y.pose.heading_rad);
      CHECK(x.pose.x != z.pose.x);
    }
  }
}

TEST_CASE("Start sampler and stage application on ParkingEnv", "[curriculum][env][data]") {
  const WorldSet& worlds = test_worlds();
  CurriculumConfig config;
  config.replay_fraction = 0.0;
  ParkingEnv env(worlds, EnvConfig{});
  apply_curriculum_stage(env, config, 1);
  StepResult out;
  env.reset(3, {}, out);
  for (int e = 0; e < 20; ++e) {
    const Pose& target = env.current_world().scenario().target;
    const double d = distance(env.state().pose, target);
    CHECK(d >= 0.5);
    CHECK(d <= 1.5);
    env.reset(std::nullopt, {}, out);
  }
  // Stage 1's limit is 100 primitive steps: pre-steering back and forth never ends otherwise.
  env.reset(std::nullopt, {}, out);
  int steps = 0;
  for (; steps < 200 && !out.truncated && !out.terminated; ++steps) {
    const int action = steps % 2 ? 6 : 7;
    env.step(&action, out);
  }
  CHECK(out.truncated);
  CHECK(steps == 100);

  SECTION("replay fraction 1 draws only earlier stages") {
    config.replay_fraction = 1.0;
    const StartSampler sampler = make_start_sampler(config, 7);
    Rng rng(9);
    for (int k = 0; k < 30; ++k) {
      const World& world = *worlds[static_cast<std::size_t>(k) % worlds.size()];
      const VehicleState s = sampler(world, 0, rng);
      CHECK(distance(s.pose, world.scenario().target) <= 10.0 + 1e-9);  // stage <= 6
    }
  }
  SECTION("stage 8 is the logged start") {
    apply_curriculum_stage(env, config, 8);
    env.reset(std::nullopt, {}, out);
    CHECK(env.state().pose.x == env.current_world().scenario().start.x);
  }
  SECTION("find_parking_env unwraps ActionChunking") {
    ActionChunking chunked(std::make_unique<ParkingEnv>(worlds, EnvConfig{}));
    CHECK(find_parking_env(chunked) == &chunked.inner());
  }
  CHECK_THROWS_WITH(make_start_sampler(config, 9), Catch::Contains("stage = 9"));
  CHECK_THROWS_WITH(make_start_sampler(config, 0), Catch::Contains("stage = 0"));
}

TEST_CASE("Success-rate promotion with hand-fed outcomes", "[curriculum][scheduler]") {
  CurriculumConfig config;
  config.window_episodes = 10;
  config.success_threshold = 0.8;
  config.min_episodes_per_stage = 15;
  CurriculumScheduler scheduler(config);
  std::vector<std::string> log;
  scheduler.set_promotion_callback([&](const PromotionEvent& e) { log.push_back(e.message()); });
  CHECK(scheduler.stage() == 1);
  CHECK(scheduler.current().max_episode_steps == 100);
  // 10 successes: the window is full and perfect, but the stage minimum (15) is not reached.
  for (int i = 0; i < 10; ++i) scheduler.record_episode(true);
  CHECK(scheduler.success_rate() == 1.0);
  CHECK_FALSE(scheduler.maybe_promote(1000));
  // 3 failures, 2 successes: 15 episodes, window = last 10 = 5 ok + 3 fail + 2 ok = 0.7.
  for (int i = 0; i < 3; ++i) scheduler.record_episode(false);
  for (int i = 0; i < 2; ++i) scheduler.record_episode(true);
  CHECK(scheduler.window_size() == 10);
  CHECK(scheduler.success_rate() == Approx(0.7));
  CHECK_FALSE(scheduler.maybe_promote(2000));
  scheduler.record_episode(true);  // window: 4 ok + 3 fail + 3 ok = 0.7 (an ok left, an ok came)
  CHECK(scheduler.success_rate() == Approx(0.7));
  scheduler.record_episode(true);  // 3 ok + 3 fail + 4 ok
  scheduler.record_episode(true);
  scheduler.record_episode(true);
  scheduler.record_episode(true);  // 3 fail + 7 ok... the failures leave next
  CHECK(scheduler.success_rate() == Approx(0.7));
  scheduler.record_episode(true);  // 2 fail + 8 ok = 0.8
  CHECK(scheduler.success_rate() == Approx(0.8));
  CHECK(scheduler.maybe_promote(1234567));
  CHECK(scheduler.stage() == 2);
  REQUIRE(log.size() == 1);
  CHECK(log[0] == "curriculum: stage 1 -> 2 at 1.2M steps (success 0.80 over 10)");
  // A new stage starts with an empty window.
  CHECK(scheduler.window_size() == 0);
  CHECK(scheduler.episodes_in_stage() == 0);
  CHECK_FALSE(scheduler.maybe_promote(1300000));
  // Straight to the last stage, which never promotes further.
  for (int stage = 2; stage < 8; ++stage) {
    for (int i = 0; i < 15; ++i) scheduler.record_episode(true);
    CHECK(scheduler.maybe_promote(2000000 + stage));
  }
  CHECK(scheduler.stage() == 8);
  for (int i = 0; i < 15; ++i) scheduler.record_episode(true);
  CHECK_FALSE(scheduler.maybe_promote(9000000));
  CHECK(log.size() == 7);
  CHECK(log.back() == "curriculum: stage 7 -> 8 at 2.0M steps (success 1.00 over 10)");
}

TEST_CASE("Fixed-schedule promotion", "[curriculum][scheduler]") {
  CurriculumConfig config;
  config.rule = PromotionRule::FixedSchedule;
  CHECK_THROWS_WITH(config.validate(), Catch::Contains("stage_env_steps.size() = 0"));
  config.stage_env_steps = {100, 200, 300, 400, 500, 600, 700};
  CurriculumScheduler scheduler(config);
  CHECK_FALSE(scheduler.maybe_promote(99));
  CHECK(scheduler.maybe_promote(100));
  CHECK(scheduler.stage() == 2);
  CHECK_FALSE(scheduler.maybe_promote(299));
  CHECK(scheduler.maybe_promote(350));  // 250 >= 200
  CHECK(scheduler.stage() == 3);
  CHECK_FALSE(scheduler.maybe_promote(649));
  CHECK(scheduler.maybe_promote(650));
  CHECK(scheduler.stage() == 4);
}

TEST_CASE("Success-rate promotion with a step cap per stage", "[curriculum][scheduler]") {
  CurriculumConfig config;
  config.window_episodes = 4;
  config.min_episodes_per_stage = 4;
  config.max_stage_env_steps = 1000;
  CurriculumScheduler scheduler(config);
  for (int i = 0; i < 10; ++i) scheduler.record_episode(false);  // never good enough
  CHECK_FALSE(scheduler.maybe_promote(999));
  CHECK(scheduler.maybe_promote(1000));  // the cap
  CHECK(scheduler.stage() == 2);
  CHECK_FALSE(scheduler.maybe_promote(1999));
  for (int i = 0; i < 4; ++i) scheduler.record_episode(true);
  CHECK(scheduler.maybe_promote(1500));  // the success rate still promotes before the cap
  CHECK(scheduler.stage() == 3);
  CHECK_FALSE(scheduler.maybe_promote(2499));
  CHECK(scheduler.maybe_promote(2500));
  config.max_stage_env_steps = -1;
  CHECK_THROWS_WITH(config.validate(), Catch::Contains("max_stage_env_steps"));
}

TEST_CASE("Scheduler state round trip", "[curriculum][scheduler]") {
  CurriculumConfig config;
  config.window_episodes = 4;
  config.min_episodes_per_stage = 0;
  CurriculumScheduler a(config);
  for (bool ok : {true, false, true, true, false, true}) a.record_episode(ok);  // window 1 1 0 1
  const CurriculumState s = a.state();
  CHECK(s.stage == 1);
  CHECK(s.episodes_in_stage == 6);
  CHECK(s.window == std::vector<std::uint8_t>{1, 1, 0, 1});
  CurriculumScheduler b(config);
  b.restore(s);
  CHECK(b.success_rate() == a.success_rate());
  CHECK(b.episodes_in_stage() == 6);
  a.record_episode(true);  // the oldest (1) leaves in both
  b.record_episode(true);
  CHECK(b.state().window == a.state().window);
  CHECK(a.maybe_promote(10) == b.maybe_promote(10));
  CHECK(a.stage() == b.stage());

  CHECK_THROWS_WITH(b.restore({9, 0, 0, {}}), Catch::Contains("CurriculumState.stage = 9"));
  CHECK_THROWS_WITH(b.restore({1, 0, 0, {1, 1, 1, 1, 1}}),
                    Catch::Contains("CurriculumState.window.size() = 5"));
}

TEST_CASE("Curriculum config errors name the field and value", "[curriculum][config]") {
  CurriculumConfig c;
  c.stages[2].min_distance_m = -1.0;
  CHECK_THROWS_WITH(c.validate(),
                    Catch::Contains("CurriculumConfig.stages[2].min_distance_m = -1"));
  c = {};
  c.stages[4].max_heading_deg = 200.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("stages[4].max_heading_deg = 200"));
  c = {};
  c.stages[0].max_episode_steps = 0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("stages[0].max_episode_steps = 0"));
  c = {};
  c.success_threshold = 1.5;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("CurriculumConfig.success_threshold = 1.5"));
  c = {};
  c.replay_fraction = -0.1;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("replay_fraction = -0.1"));
  c = {};
  c.rollout.step_m = 0.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("RolloutConfig.step_m = 0"));
  c = {};
  c.stages.clear();
  CHECK_THROWS_WITH(CurriculumScheduler(c), Catch::Contains("CurriculumConfig.stages"));
}
