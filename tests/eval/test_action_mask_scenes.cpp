// Action masks on generated and real scenes: the mask agrees with the evaluator's check of every
// simulated primitive on 100,000 random states, and a trained policy's masked greedy rollout
// never collides nor leaves the bounds (bundled scenes, generated scenes, and ParkBench's where
// the data is present).
#include <catch2/catch.hpp>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/env/action_mask.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/score/metrics.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {

constexpr generator::Family kMaskFamilies[] = {generator::Family::RearIn, generator::Family::HeadIn,
                                               generator::Family::Parallel,
                                               generator::Family::Angled};

//! `per_family` unchecked scenes of each family (the default level), from the training range.
std::vector<Scenario> mask_generated_scenes(int per_family) {
  const generator::GeneratorConfig config = generator::default_generator_config();
  std::vector<Scenario> scenes;
  for (const generator::Family family : kMaskFamilies)
    for (int i = 0; i < per_family; ++i)
      scenes.push_back(
          generator::generate_scene(config, family, "", 4242, static_cast<std::size_t>(i)));
  return scenes;
}

std::filesystem::path fixture_policy() { return test::generated_scenes_policy(); }

//! The masked greedy rollout (the default RlPlanner) of every scene: no pose of the path may
//! collide under the evaluator's checker (all obstacles) nor leave the env's bounds. Returns how
//! many reached the goal.
int mask_check_rollouts(const std::vector<Scenario>& scenes) {
  RlPlannerConfig config;
  config.policy = fixture_policy().string();
  REQUIRE(config.action_mask == ActionMaskKind::Exact);
  RlPlanner planner(config);
  score::SuccessCriteria criteria;
  criteria.vehicle = planner.env_config().vehicle;
  criteria.collision = planner.env_config().collision;
  int successes = 0;
  for (const Scenario& scene : scenes) {
    const CollisionChecker all_obstacles(scene, criteria.vehicle, criteria.collision);
    const World world(scene, planner.env_config());
    if (all_obstacles.collides(scene.start)) continue;
    PlanOptions options;
    options.time_budget_s = 1e9;  // the rollout's own step limit ends it
    const PlanResult result = planner.plan(scene, options);
    INFO(scene.name << ": " << result.message);
    REQUIRE(!result.path.empty());
    CHECK(score::first_collision(result.path, all_obstacles) == result.path.size());
    for (const PathPoint& p : result.path) {
      if (world.bounds().contains({p.pose.x, p.pose.y})) continue;
      FAIL_CHECK("the path leaves the bounds");
      break;
    }
    CHECK(result.message.find("collision") == std::string::npos);
    CHECK(result.message.find("out_of_bounds") == std::string::npos);
    successes += result.status == PlanStatus::Success ? 1 : 0;
  }
  return successes;
}

}  // namespace

TEST_CASE("Action mask: agrees with the evaluator's check on 100,000 random states",
          "[action_mask][property]") {
  const std::vector<Scenario> scenes = mask_generated_scenes(5);
  EnvConfig config;
  const int states_per_scene = 100'000 / static_cast<int>(scenes.size()) + 1;
  Rng rng(2026);
  long states = 0, masked = 0, allowed = 0, disagreements = 0;
  for (const Scenario& scene : scenes) {
    const ParkingEnv env(make_worlds({scene}, config), config);
    const CollisionChecker evaluator(scene, config.vehicle, config.collision);
    const Bounds& bounds = env.current_world().bounds();
    for (int k = 0; k < states_per_scene; ++k) {
      // Half the states around the slot and the start, where the obstacles are; half anywhere in
      // the bounds (and a little beyond, to test the bounds too).
      LookaheadState s;
      const Pose& centre = k % 4 == 0 ? scene.start : scene.target;
      if (k % 2 == 0) {
        s.vehicle.pose = {centre.x + rng.uniform(-3.0, 3.0), centre.y + rng.uniform(-3.0, 3.0),
                          rng.uniform(-kPi, kPi)};
      } else {
        s.vehicle.pose = {rng.uniform(bounds.min_x - 0.3, bounds.max_x + 0.3),
                          rng.uniform(bounds.min_y - 0.3, bounds.max_y + 0.3),
                          rng.uniform(-kPi, kPi)};
      }
      s.vehicle.steer_rad = rng.uniform(-1.0, 1.0) * config.vehicle.max_steer_rad;
      s.steps = static_cast<int>(rng.below(10));
      const PrimitiveMask mask = allowed_primitives(env, s, ActionMaskKind::Exact);
      for (int j = 0; j < static_cast<int>(kNumPrimitives); ++j) {
        const VehicleState next = bicycle_step(
            s.vehicle, config.actions.control(static_cast<std::size_t>(j)), config.vehicle);
        const bool evaluator_allows =
            !evaluator.collides(next.pose) && bounds.contains({next.pose.x, next.pose.y});
        disagreements += allows(mask, j) != evaluator_allows ? 1 : 0;
        (allows(mask, j) ? allowed : masked) += 1;
      }
      ++states;
    }
  }
  INFO(states << " states, " << masked << " masked and " << allowed << " allowed primitives");
  CHECK(states >= 100'000);
  CHECK(disagreements == 0);
  // Both verdicts are common, so that a mask that always says one thing would fail.
  CHECK(masked > states);
  CHECK(allowed > states);
}

TEST_CASE("Action mask: a trained policy's masked greedy rollout never crashes (bundled)",
          "[action_mask][policy]") {
  std::vector<Scenario> scenes;
  for (const auto& file : test::json_files(test::bundled_dir()))
    scenes.push_back(load_scenario(file));
  REQUIRE(!scenes.empty());
  mask_check_rollouts(scenes);
}

TEST_CASE("Action mask: a trained policy's masked greedy rollout never crashes (generated)",
          "[action_mask][policy]") {
  mask_check_rollouts(mask_generated_scenes(3));
}

TEST_CASE("Action mask: a trained policy's masked greedy rollout never crashes (ParkBench)",
          "[action_mask][policy][parkbench]") {
  const std::vector<std::filesystem::path> files = test::dataset_files(test::Dataset::ParkBench);
  if (files.empty()) return;
  std::vector<Scenario> scenes;
  for (const auto& file : files) scenes.push_back(load_scenario(file));
  mask_check_rollouts(scenes);
}
