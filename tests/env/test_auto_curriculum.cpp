// Automatic curriculum: promotion, demotion, mastery and unlocking by hand-fed outcomes; the
// weights and the scenario chooser that follows them; per-scene stages and step limits in the
// env; thread-count independence; the state's text round trip and its errors.
#include <catch2/catch.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/auto_curriculum.hpp"
#include "parkbench/env/curriculum_spawn.hpp"
#include "parkbench/env/vector_env.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {
const WorldSet& bundled_worlds() {
  static const WorldSet worlds = [] {
    std::vector<Scenario> scenes;
    for (const auto& file : test::json_files(test::bundled_dir()))
      scenes.push_back(load_scenario(file));
    return make_worlds(scenes, EnvConfig{});
  }();
  return worlds;
}

//! Worlds 0-1: rear_in/easy, 2: rear_in/hard, 3-4: parallel/easy.
SceneGroups three_groups() {
  SceneGroups g;
  g.groups = {{"rear_in/easy", "rear_in", 0},
              {"rear_in/hard", "rear_in", 1},
              {"parallel/easy", "parallel", 0}};
  g.scenario_group = {0, 0, 1, 2, 2};
  return g;
}

CurriculumConfig three_stages() {
  CurriculumConfig c;
  c.stages = {{StartMode::RolloutHeading, 0.5, 1.5, 20.0, 50},
              {StartMode::RolloutHeading, 1.0, 3.0, 40.0, 120},
              {StartMode::LoggedStart, 0.0, 0.0, 0.0, 300}};
  c.replay_fraction = 0.0;
  return c;
}

AutoCurriculumConfig small_config() {
  AutoCurriculumConfig c;
  c.enabled = true;
  c.window_episodes = 10;
  c.min_episodes = 10;
  c.mastered_weight = 0.25;
  return c;
}

//! n episodes of world `world`, the first `successes` of them successful.
void feed(AutoCurriculum& a, int world, int n, int successes) {
  for (int k = 0; k < n; ++k) a.record_episode(world, k < successes);
}
}  // namespace

TEST_CASE("Groups are promoted at hi, demoted below lo, mastered at the last stage",
          "[auto_curriculum]") {
  AutoCurriculum a(small_config(), three_stages(), three_groups());
  REQUIRE(a.num_groups() == 3);
  CHECK(a.unlocked(0));
  CHECK_FALSE(a.unlocked(1));  // level 1 waits for level 0 of its family
  CHECK(a.unlocked(2));
  for (int g = 0; g < 3; ++g) CHECK(a.stage(g) == 1);

  // Too few episodes: nothing moves, however good.
  feed(a, 0, 9, 9);
  CHECK(a.update(100).empty());
  feed(a, 1, 1, 1);  // world 1 is in group 0 too: now 10 of 10
  auto events = a.update(200);
  REQUIRE(events.size() == 1);
  CHECK(events[0].kind == GroupEvent::Kind::Promoted);
  CHECK(events[0].name == "rear_in/easy");
  CHECK(events[0].from_stage == 1);
  CHECK(events[0].to_stage == 2);
  CHECK(events[0].message() ==
        "auto curriculum: rear_in/easy stage 1 -> 2 at 200 steps (success 1.00)");
  CHECK(a.stage(0) == 2);
  CHECK(a.window_size(0) == 0);  // a fresh window in the new stage

  // In the band [lo, hi): stays.
  feed(a, 0, 10, 5);
  CHECK(a.update(300).empty());
  CHECK(a.stage(0) == 2);
  // Below lo: back one stage.
  feed(a, 0, 10, 2);  // the window now holds these 10: 0.2
  events = a.update(400);
  REQUIRE(events.size() == 1);
  CHECK(events[0].kind == GroupEvent::Kind::Demoted);
  CHECK(a.stage(0) == 1);
  // Stage 1 below lo: nowhere to go.
  feed(a, 0, 10, 0);
  CHECK(a.update(500).empty());
  CHECK(a.stage(0) == 1);

  // Climb to the last stage and master it: the next level of the family unlocks.
  feed(a, 0, 10, 10);
  a.update(600);
  feed(a, 0, 10, 9);  // 0.9
  a.update(700);
  CHECK(a.stage(0) == 3);
  CHECK_FALSE(a.mastered(0));
  feed(a, 0, 10, 8);  // exactly hi = 0.8
  events = a.update(800);
  REQUIRE(events.size() == 2);
  CHECK(events[0].kind == GroupEvent::Kind::Mastered);
  CHECK(events[1].kind == GroupEvent::Kind::Unlocked);
  CHECK(events[1].name == "rear_in/hard");
  CHECK(a.mastered(0));
  CHECK(a.unlocked(1));
  CHECK(a.update(900).empty());  // mastered stays mastered while it holds

  // A mastered group that forgets loses its mastery first (same stage), then can be demoted.
  feed(a, 0, 10, 1);
  events = a.update(1000);
  REQUIRE(events.size() == 1);
  CHECK(events[0].kind == GroupEvent::Kind::Unmastered);
  CHECK(a.stage(0) == 3);
  CHECK_FALSE(a.mastered(0));
  CHECK(a.unlocked(1));  // an unlocked level is never locked again
  feed(a, 0, 10, 1);
  events = a.update(1100);
  REQUIRE(events.size() == 1);
  CHECK(events[0].kind == GroupEvent::Kind::Demoted);
  CHECK(a.stage(0) == 2);

  // Groups are independent: the parallel group never moved.
  CHECK(a.stage(2) == 1);
  CHECK(a.window_size(2) == 0);
  CHECK_THROWS_AS(a.record_episode(5, true), Error);
}

TEST_CASE("A stage cap moves a group on from a plateau above lo", "[auto_curriculum]") {
  AutoCurriculumConfig config = small_config();
  config.max_stage_episodes = 30;
  AutoCurriculum a(config, three_stages(), three_groups());
  feed(a, 0, 20, 10);  // 0.5 over the window, 20 episodes in the stage
  CHECK(a.update(0).empty());
  feed(a, 0, 10, 5);  // 30 episodes in the stage, window 0.5 >= lo
  auto events = a.update(0);
  REQUIRE(events.size() == 1);
  CHECK(events[0].kind == GroupEvent::Kind::Promoted);
  // Below lo the cap does not promote (it demotes, as always).
  feed(a, 0, 30, 2);
  events = a.update(0);
  REQUIRE(events.size() == 1);
  CHECK(events[0].kind == GroupEvent::Kind::Demoted);
}

TEST_CASE("Weights: locked 0, mastered the replay weight, learning 1", "[auto_curriculum]") {
  AutoCurriculum a(small_config(), three_stages(), three_groups());
  CHECK(a.weights() == std::vector<double>{1.0, 0.0, 1.0});
  CHECK(a.shares() == std::vector<double>{0.5, 0.0, 0.5});
  for (int s = 0; s < 3; ++s) {
    feed(a, 0, 10, 10);
    a.update(0);
  }
  REQUIRE(a.mastered(0));
  CHECK(a.weights() == std::vector<double>{0.25, 1.0, 1.0});
  const std::vector<double> shares = a.shares();
  CHECK(shares[0] == Approx(0.25 / 2.25));
  CHECK(shares[1] == Approx(1.0 / 2.25));
}

TEST_CASE("The env draws scenes by group weight and spawns at each group's stage",
          "[auto_curriculum][env]") {
  const WorldSet& worlds = bundled_worlds();
  REQUIRE(worlds.size() == 5);
  AutoCurriculum a(small_config(), three_stages(), three_groups());
  // Group 0 to the last stage (logged starts), group 2 stays at stage 1.
  feed(a, 0, 10, 10);
  a.update(0);
  feed(a, 0, 10, 10);
  a.update(0);
  REQUIRE(a.stage(0) == 3);
  ParkingEnv env(worlds, EnvConfig{});
  a.apply(env);
  std::map<int, int> counts;
  env.reset(std::uint64_t{5});
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const StepResult r = env.reset();
    const int world = r.info.scenario_index;
    ++counts[world];
    const Pose& start = worlds[static_cast<std::size_t>(world)]->scenario().start;
    if (world <= 1) {
      // Stage 3 of group 0: the logged start.
      CHECK(env.state().pose.x == start.x);
      CHECK(env.state().pose.y == start.y);
    } else {
      CHECK(world >= 3);  // group 1 (world 2) is locked
    }
  }
  CHECK(counts[2] == 0);
  // Shares 0.5 / 0.5 between the two unlocked groups, uniform inside each.
  CHECK(counts[0] + counts[1] == Approx(n / 2).margin(n * 0.05));
  CHECK(counts[0] == Approx(n / 4).margin(n * 0.05));
  CHECK(counts[3] == Approx(n / 4).margin(n * 0.05));

  // Step limits follow each scene's group stage: steering in place never ends an episode
  // before its limit.
  ResetOptions options;
  options.scenario_index = 0;
  StepResult r = env.reset(std::nullopt, options);
  int steps = 0;
  const int idle = 6;  // pre-steer right: no motion
  while (!r.terminated && !r.truncated) {
    r = env.step(idle);
    ++steps;
  }
  CHECK(r.truncated);
  CHECK(steps == 300);
  options.scenario_index = 3;
  r = env.reset(std::nullopt, options);
  steps = 0;
  while (!r.terminated && !r.truncated) {
    r = env.step(idle);
    ++steps;
  }
  CHECK(r.truncated);
  CHECK(steps == 50);
}

TEST_CASE("Recovery starts take their share of a scene's episodes, other scenes draw as before",
          "[auto_curriculum][env]") {
  const WorldSet& worlds = bundled_worlds();
  // A collision-free state of world 3 that no stage-1 spawn repeats exactly.
  Rng state_rng(11);
  VehicleState recovery =
      rollout_from_target(*worlds[3], three_stages().stages[1], RolloutConfig{}, state_rng);
  recovery.pose.x += 1e-9;
  REQUIRE_FALSE(worlds[3]->checker().collides(recovery.pose));
  // The starts of the first n resets, from one seed.
  auto resets = [&](const AutoCurriculum& a, int n) {
    ParkingEnv env(worlds, EnvConfig{});
    a.apply(env);
    env.reset(std::uint64_t{5});
    std::vector<std::pair<int, VehicleState>> out;
    for (int k = 0; k < n; ++k) {
      const int world = env.reset().info.scenario_index;
      out.emplace_back(world, env.state());
    }
    return out;
  };
  auto same = [](const VehicleState& a, const VehicleState& b) {
    return a.pose.x == b.pose.x && a.pose.y == b.pose.y &&
           a.pose.heading_rad == b.pose.heading_rad && a.steer_rad == b.steer_rad;
  };
  AutoCurriculum plain(small_config(), three_stages(), three_groups());
  const auto before = resets(plain, 400);

  // Starts for world 2 only, whose group is locked: no episode of it, so nothing changes.
  auto starts = std::make_shared<RecoveryStarts>(worlds.size());
  (*starts)[2] = {VehicleState{worlds[2]->scenario().start, 0.0}};
  AutoCurriculum locked(small_config(), three_stages(), three_groups());
  locked.set_recovery_starts(starts, 1.0);
  const auto unchanged = resets(locked, 400);
  REQUIRE(unchanged.size() == before.size());
  for (std::size_t k = 0; k < before.size(); ++k) {
    CHECK(unchanged[k].first == before[k].first);
    CHECK(same(unchanged[k].second, before[k].second));
  }

  // Starts for world 3 at a share of 0.5: about half of its episodes begin there, no other
  // world's; at 0 none does.
  (*starts)[3] = {recovery};
  AutoCurriculum half(small_config(), three_stages(), three_groups());
  half.set_recovery_starts(starts, 0.5);
  int world3 = 0;
  int at_recovery = 0;
  for (const auto& [world, state] : resets(half, 2000)) {
    if (world == 3) ++world3;
    if (same(state, recovery)) {
      CHECK(world == 3);
      ++at_recovery;
    }
  }
  CHECK(world3 > 300);
  CHECK(at_recovery == Approx(world3 / 2).margin(world3 * 0.1));
  AutoCurriculum off(small_config(), three_stages(), three_groups());
  off.set_recovery_starts(starts, 0.0);
  for (const auto& [world, state] : resets(off, 400)) CHECK_FALSE(same(state, recovery));

  CHECK_THROWS_WITH(off.set_recovery_starts(starts, 1.5), Catch::Contains("fraction"));
  CHECK_THROWS_WITH(off.set_recovery_starts(std::make_shared<RecoveryStarts>(2), 0.5),
                    Catch::Contains("starts.size()"));
}

TEST_CASE("Scenario choice and spawns do not depend on the thread count",
          "[auto_curriculum][threads]") {
  const WorldSet& worlds = bundled_worlds();
  auto run = [&](int threads) {
    AutoCurriculum a(small_config(), three_stages(), three_groups());
    VectorEnvConfig vc;
    vc.num_envs = 4;
    vc.num_threads = threads;
    VectorEnv envs(
        [&](int) {
          return std::make_unique<ActionChunking>(std::make_unique<ParkingEnv>(worlds, EnvConfig{}),
                                                  ActionChunkingConfig{});
        },
        vc);
    std::vector<int> scenes;
    std::vector<int> steps;
    envs.set_episode_callback([&](const EpisodeStats& s, const StepInfo&) {
      scenes.push_back(s.scenario_index);
      steps.push_back(s.length);
      a.record_episode(s.scenario_index, s.success);
    });
    a.apply(envs);
    envs.reset(std::uint64_t{3});
    Rng rng(9);
    std::vector<int> actions(static_cast<std::size_t>(envs.num_envs() * envs.action_space().heads));
    for (int t = 0; t < 300; ++t) {
      for (int& x : actions) x = static_cast<int>(rng.below(8));
      envs.step(actions.data());
      if (!a.update(envs.env_steps()).empty()) a.apply(envs);  // between steps, as the trainer
    }
    return std::make_pair(scenes, steps);
  };
  const auto one = run(1);
  const auto three = run(3);
  CHECK(one.first.size() > 20);
  CHECK(one == three);
}

TEST_CASE("Auto-curriculum state survives its text round trip, and bad text is rejected",
          "[auto_curriculum][checkpoint]") {
  AutoCurriculum a(small_config(), three_stages(), three_groups());
  for (int s = 0; s < 3; ++s) {
    feed(a, 0, 10, 10);
    a.update(0);
  }
  feed(a, 3, 7, 3);
  feed(a, 2, 4, 1);
  const std::string text = a.serialize_state();
  AutoCurriculum b(small_config(), three_stages(), three_groups());
  b.restore_serialized(text, "ckpt");
  CHECK(b.serialize_state() == text);
  for (int g = 0; g < 3; ++g) {
    CHECK(b.stage(g) == a.stage(g));
    CHECK(b.mastered(g) == a.mastered(g));
    CHECK(b.unlocked(g) == a.unlocked(g));
    CHECK(b.success_rate(g) == a.success_rate(g));
    CHECK(b.window_size(g) == a.window_size(g));
  }
  CHECK(b.weights() == a.weights());
  // Further updates agree too.
  feed(a, 3, 3, 3);
  feed(b, 3, 3, 3);
  CHECK(a.update(5).size() == b.update(5).size());
  CHECK(a.serialize_state() == b.serialize_state());

  AutoCurriculum c(small_config(), three_stages(), three_groups());
  CHECK_THROWS_WITH(c.restore_serialized("rear_in/easy 1 1 0 0 0 -\n", "ckpt"),
                    Catch::Contains("group"));  // too few groups
  CHECK_THROWS_WITH(c.restore_serialized("other 1 1 0 0 0 -\n", "ckpt"),
                    Catch::Contains("'other'"));
  CHECK_THROWS_WITH(c.restore_serialized("rear_in/easy 1 1 0 x 0 -\n", "ckpt"),
                    Catch::Contains("is not 'name stage"));
  std::string bad_stage = text;
  bad_stage.replace(bad_stage.find(' ') + 1, 1, "9");
  CHECK_THROWS_WITH(c.restore_serialized(bad_stage, "ckpt"), Catch::Contains("stage = 9"));
}

TEST_CASE("Scene groups and the config are validated", "[auto_curriculum][config]") {
  SceneGroups g = three_groups();
  CHECK_NOTHROW(g.validate(5));
  CHECK_THROWS_WITH(g.validate(4), Catch::Contains("scenario_group.size()"));
  g.scenario_group = {0, 0, 0, 2, 2};
  CHECK_THROWS_WITH(g.validate(5), Catch::Contains("has no worlds"));
  g = three_groups();
  g.groups[1].level = 2;
  CHECK_THROWS_WITH(g.validate(5), Catch::Contains("levels of family 'rear_in'"));
  g = three_groups();
  g.groups[2].name = "rear_in/easy";
  CHECK_THROWS_WITH(g.validate(5), Catch::Contains("is not unique"));
  AutoCurriculumConfig c;
  c.hi = 0.2;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("hi = 0.2"));
  c = {};
  c.mastered_weight = 2.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("mastered_weight"));
  ParkingEnv env(bundled_worlds(), EnvConfig{});
  CHECK_THROWS_WITH(env.set_scenario_step_limits({10, 10}),
                    Catch::Contains("scenario_step_limits"));
  CHECK_THROWS_WITH(env.set_scenario_step_limits({10, 10, 0, 10, 10}),
                    Catch::Contains("scenario_step_limits[2]"));
  env.set_scenario_chooser([](Rng&) { return 7; });
  CHECK_THROWS_WITH(env.reset(), Catch::Contains("scenario chooser"));
}
