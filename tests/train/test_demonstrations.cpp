// Demonstrations: expert generation, the JSON file, replay into cloning samples, and the
// Demonstration curriculum starts.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "parkbench/core/clearance.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/env/curriculum.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/rl/demonstration.hpp"
#include "parkbench/rl/trainer.hpp"
#include "parkbench/train/demonstration_search.hpp"
#include "rl_test_network.hpp"
#include "test_support.hpp"

using namespace parkbench;
using namespace parkbench::train;
namespace fs = std::filesystem;

namespace {
WorldSet angled_world(const EnvConfig& env) {
  return make_worlds({load_scenario(test::bundled_dir() / "angled_slot.json")}, env);
}

DemonstrationConfig small_config(int threads) {
  DemonstrationConfig c;
  c.extra_per_scenario = 2;  // one around the logged start, one along the demonstration
  c.threads = threads;
  c.seed = 11;
  return c;
}

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("parkbench_test_" + name);
}

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}
}  // namespace

TEST_CASE("demonstrations: generated, replayed to the goal, independent of threads",
          "[demonstrations]") {
  const EnvConfig env;
  const WorldSet worlds = angled_world(env);
  int last_done = 0;
  const DemonstrationSet one = generate_demonstrations(worlds, env, small_config(1),
                                                       [&](int done, int) { last_done = done; });
  INFO((one.failures.empty() ? "" : one.failures.front().reason));
  REQUIRE(one.demos.size() == 3);
  CHECK(one.searches == 3);
  CHECK(last_done == 3);
  CHECK(one.demos.front().start.pose.x == worlds[0]->scenario().start.x);  // logged start first
  CHECK(one.demos.front().start.steer_rad == 0.0);

  const DemonstrationSet two = generate_demonstrations(worlds, env, small_config(2));
  REQUIRE(two.demos.size() == one.demos.size());
  for (std::size_t i = 0; i < one.demos.size(); ++i) {
    CHECK(two.demos[i].actions == one.demos[i].actions);
    CHECK(two.demos[i].start.pose.x == one.demos[i].start.pose.x);
  }

  SECTION("replay gives one sample per chunk and the returns of the episode") {
    ActionChunkingConfig chunking;  // h = 4, sequence
    std::vector<rl::ReplayFailure> failures;
    const rl::DemoSamples samples =
        rl::replay_demonstrations(one.demos, worlds, env, chunking, &failures);
    CHECK(failures.empty());
    std::size_t expected = 0;
    for (const rl::Demonstration& d : one.demos) expected += (d.actions.size() + 3) / 4;
    CHECK(samples.size() == static_cast<int>(expected));
    CHECK(samples.heads == 4);
    CHECK(samples.actions.size() == expected * 4);
    // The first decision of the first demonstration: return = goal + time per step + gear changes.
    const std::size_t n = one.demos.front().actions.size();
    CHECK(samples.returns.front() > 3.0 - 0.01 * static_cast<double>(n) - 0.2);
    CHECK(samples.returns.front() <= 3.0 - 0.01 * static_cast<double>(n) + 1e-5);
    // The last decision of a demonstration ends the episode at the goal.
    CHECK(samples.returns[static_cast<std::size_t>((n + 3) / 4 - 1)] > 2.9);
  }

  SECTION("unknown scenarios and failing replays are reported, not trained on") {
    std::vector<rl::Demonstration> demos = {one.demos.front(), one.demos.front()};
    demos[0].scenario = "not_loaded";
    demos[1].actions.resize(demos[1].actions.size() / 2);  // stops half-way
    std::vector<rl::ReplayFailure> failures;
    const rl::DemoSamples samples = rl::replay_demonstrations(demos, worlds, env, {}, &failures);
    CHECK(samples.size() == 0);
    REQUIRE(failures.size() == 2);
    CHECK_THAT(failures[0].reason, Catch::Contains("not_loaded"));
    CHECK_THAT(failures[1].reason, Catch::Contains("replay ended"));
  }

  SECTION("the file round-trips") {
    const fs::path file = temp_file("demos.json");
    rl::save_demonstrations(one.demos, file);
    const auto loaded = rl::load_demonstrations(file);
    REQUIRE(loaded.size() == one.demos.size());
    for (std::size_t i = 0; i < loaded.size(); ++i) {
      CHECK(loaded[i].scenario == one.demos[i].scenario);
      CHECK(loaded[i].actions == one.demos[i].actions);
      CHECK(loaded[i].start.pose.heading_rad == one.demos[i].start.pose.heading_rad);
      CHECK(loaded[i].start.steer_rad == one.demos[i].start.steer_rad);
    }
    fs::remove(file);
  }

  SECTION("Demonstration stages start on a demonstration, at the drawn share") {
    const auto states = std::make_shared<const DemonstrationStates>(
        rl::demonstration_states(one.demos, worlds, env));
    REQUIRE(states->size() == 1);
    REQUIRE((*states)[0].size() == 3);
    CHECK((*states)[0][0].size() == one.demos[0].actions.size());
    CurriculumStage stage;
    stage.mode = StartMode::Demonstration;
    stage.min_share = 1.0;
    stage.max_share = 1.0;
    Rng rng(1);
    for (int i = 0; i < 20; ++i) {
      const VehicleState s = demonstration_start(*worlds[0], 0, stage, {}, states.get(), rng);
      bool is_a_start = false;
      for (const auto& demo : (*states)[0])
        is_a_start =
            is_a_start || (s.pose.x == demo.front().pose.x && s.pose.y == demo.front().pose.y);
      CHECK(is_a_start);
    }
    stage.min_share = 0.0;
    stage.max_share = 0.0;
    const VehicleState last = demonstration_start(*worlds[0], 0, stage, {}, states.get(), rng);
    const Pose& target = worlds[0]->scenario().target;
    CHECK(std::hypot(last.pose.x - target.x, last.pose.y - target.y) < 0.5);
    // Without demonstrations: a rollout spawn, collision-free.
    stage.min_distance_m = 1.0;
    stage.max_distance_m = 2.0;
    const VehicleState fallback = demonstration_start(*worlds[0], 0, stage, {}, nullptr, rng);
    CHECK(!worlds[0]->checker().collides(fallback.pose));
    stage.max_share = 1.5;
    CHECK_THROWS_WITH(stage.validate(1), Catch::Contains("max_share"));
  }

  SECTION("under a wider safety margin, paths that come closer are left out of the starts") {
    // The margin that the closest pass of the first demonstration leaves no room for.
    double closest = 1e9;
    for (const VehicleState& s : rl::demonstration_path(one.demos.front(), env))
      closest =
          std::min(closest, footprint_clearance(worlds[0]->scenario(), env.vehicle, s.pose, 1.0));
    REQUIRE(closest < 0.5);
    EnvConfig wide = env;
    wide.collision.safety_margin_m = closest + 0.01;
    const WorldSet tight = make_worlds({worlds[0]->scenario()}, wide);
    const DemonstrationStates kept = rl::demonstration_states(one.demos, tight, wide);
    REQUIRE(kept.size() == 1);
    CHECK(kept[0].size() < one.demos.size());
    for (const auto& path : kept[0])
      for (const VehicleState& s : path) CHECK(!tight[0]->checker().collides(s.pose));
  }
}

TEST_CASE("malformed demonstration files give clear errors", "[demonstrations]") {
  const fs::path file = temp_file("bad_demos.json");
  auto error_of = [&](const std::string& text) {
    write(file, text);
    try {
      rl::load_demonstrations(file);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head =
      R"({"format": "parkbench-demonstrations", "version": 1, "demonstrations": [)";
  CHECK_THAT(error_of("{\"format\": \"parkbench-demonstrations\", \"vers"),
             Catch::Contains("malformed JSON"));
  CHECK_THAT(error_of("[1, 2]"), Catch::Contains("not a demonstrations file"));
  CHECK_THAT(
      error_of(R"({"format": "parkbench-demonstrations", "version": 7, "demonstrations": []})"),
      Catch::Contains("version 7"));
  CHECK_THAT(error_of(head + R"({"scenario": "a", "start": [0, 0, 0], "actions": [1]}]})"),
             Catch::Contains("start_steer_rad"));
  CHECK_THAT(
      error_of(
          head +
          R"({"scenario": "a", "start": [0, "x", 0], "start_steer_rad": 0, "actions": [1]}]})"),
      Catch::Contains("start[1] is not a number"));
  CHECK_THAT(
      error_of(
          head +
          R"({"scenario": "a", "start": [0, 1e999, 0], "start_steer_rad": 0, "actions": [1]}]})"),
      Catch::Contains("malformed JSON") || Catch::Contains("not finite"));
  CHECK_THAT(
      error_of(head +
               R"({"scenario": "a", "start": [0, 0, 0], "start_steer_rad": 0, "actions": [9]}]})"),
      Catch::Contains("not a primitive index"));
  CHECK_THAT(
      error_of(head +
               R"({"scenario": "a", "start": [0, 0, 0], "start_steer_rad": 0, "actions": []}]})"),
      Catch::Contains("non-empty"));
  fs::remove(file);
  CHECK_THROWS_WITH(rl::load_demonstrations(file), Catch::Contains("cannot open"));
}

TEST_CASE("PPO with the behaviour-cloning term trains on Demonstration stages, reproducibly",
          "[demonstrations][ppo]") {
  const EnvConfig env;
  const WorldSet worlds = angled_world(env);
  const DemonstrationSet set = generate_demonstrations(worlds, env, small_config(2));
  REQUIRE(set.demos.size() == 3);
  const fs::path file = temp_file("ppo_demos.json");
  rl::save_demonstrations(set.demos, file);

  rl::TrainConfig c;
  c.seed = 3;
  c.num_envs = 2;
  c.num_threads = 2;
  c.ppo.n_steps = 16;
  c.ppo.batch_size = 16;
  c.ppo.n_epochs = 2;
  c.ppo.bc_coef = 0.5;
  c.ppo.bc_batch_size = 8;
  c.network = test::small_network();
  c.total_env_steps = 6 * 16 * 2 * 4;  // six updates of 2 envs x 16 decisions x 4 steps
  CurriculumStage stage;
  stage.mode = StartMode::Demonstration;
  stage.max_share = 0.3;
  stage.max_episode_steps = 100;
  c.curriculum.stages = {stage};
  c.demonstrations = file.string();

  struct Record : rl::TrainCallback {
    std::vector<double> bc;
    bool on_update(rl::Trainer&, const rl::TrainProgress& p) override {
      bc.push_back(p.ppo.bc_loss);
      return false;
    }
  };
  auto run = [&] {
    rl::Trainer trainer(c, worlds);
    const rl::DemonstrationUse& use = trainer.demonstration_use();
    CHECK(use.read == 3);
    CHECK(use.start_paths == 3);
    CHECK(use.cloned == 3);
    CHECK(use.cloning_samples > 0);
    Record record;
    trainer.train(record);
    return std::make_pair(record.bc, trainer.network().parameters());
  };
  const auto [bc, params] = run();
  REQUIRE(bc.size() >= 6);  // chunks cut short at an episode end count fewer steps
  for (double v : bc) CHECK(v > 0.0);
  const auto [bc_again, params_again] = run();
  CHECK(bc_again == bc);
  CHECK(params_again == params);

  rl::TrainConfig no_demos = c;
  no_demos.demonstrations.clear();
  CHECK_THROWS_WITH(rl::Trainer(no_demos, worlds), Catch::Contains("bc_coef"));
  rl::TrainConfig bad = c;
  bad.ppo.bc_coef = -1.0;
  CHECK_THROWS_WITH(rl::Trainer(bad, worlds), Catch::Contains("bc_coef"));
  fs::remove(file);
}

TEST_CASE("demonstrations from given states: one search each, failures listed",
          "[demonstrations]") {
  const EnvConfig env;
  const WorldSet worlds = angled_world(env);
  VehicleState start;
  start.pose = worlds[0]->scenario().start;
  VehicleState inside;
  const Point2 p = worlds[0]->scenario().obstacle_points.front();
  inside.pose = {p.x - 1.0, p.y, 0.0};
  REQUIRE(worlds[0]->checker().collides(inside.pose));
  const DemonstrationSet set =
      demonstrations_from_states(worlds, env, small_config(2), {0, 0}, {start, inside});
  CHECK(set.searches == 2);
  REQUIRE(set.demos.size() == 1);
  CHECK(set.demos[0].start.pose.x == start.pose.x);
  REQUIRE(set.failures.size() == 1);
  CHECK_FALSE(set.failures[0].logged_start);
  CHECK_THAT(set.failures[0].reason, Catch::Contains("collides"));
  CHECK_THROWS_WITH(demonstrations_from_states(worlds, env, small_config(1), {0}, {}),
                    Catch::Contains("1 world indices for 0 starts"));
  CHECK_THROWS_WITH(demonstrations_from_states(worlds, env, small_config(1), {4}, {start}),
                    Catch::Contains("out of range"));
}
