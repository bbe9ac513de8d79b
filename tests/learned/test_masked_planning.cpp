// Masked planning: the RL planner's masked greedy rollout never crashes where the unmasked one
// does, it is the unmasked rollout wherever nothing is masked, its sampled retries are masked
// too, rl_search's children come from allowed chunks only, and the exact goal shot ends on the
// target.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/learned/rl_search.hpp"
#include "parkbench/learned/safety_shield.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "test_support.hpp"
#include "untrained_policy.hpp"

using namespace parkbench;

namespace {
std::vector<Scenario> masked_planning_scenes() {
  std::vector<Scenario> scenes;
  for (const auto& file : test::json_files(test::bundled_dir()))
    scenes.push_back(load_scenario(file));
  REQUIRE(!scenes.empty());
  return scenes;
}

bool masked_planning_crashes(const PlanResult& r, const Scenario& s, const EnvConfig& env) {
  const CollisionChecker checker(s, env.vehicle, env.collision);
  for (const PathPoint& p : r.path)
    if (checker.collides(p.pose)) return true;
  return r.message.find("out_of_bounds") != std::string::npos;
}

//! A negative or NaN clearance_m is an error that names the field (RlPlannerConfig or
//! RlSearchConfig).
template <class Config>
void check_clearance_is_validated(Config bad) {
  bad.policy = "p.pbck";
  bad.clearance_m = -0.1;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("clearance_m"));
  bad.clearance_m = std::nan("");
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("clearance_m"));
}

//! A start at the origin heading +x, the target `target_x` ahead, one wall along y = wall_y.
Scenario masked_planning_wall_scene(const char* name, double target_x, double wall_y,
                                    double wall_from_x, double wall_to_x) {
  Scenario s;
  s.name = name;
  s.start = {0.0, 0.0, 0.0};
  s.target = {target_x, 0.0, 0.0};
  test::add_wall(s, {wall_from_x, wall_y}, {wall_to_x, wall_y});
  return s;
}

RlPlannerConfig masked_planner_config(ActionMaskKind kind, int max_steps) {
  RlPlannerConfig c;
  c.action_mask = kind;
  c.max_steps = max_steps;
  return c;
}
}  // namespace

TEST_CASE("Masked RL planner: an untrained policy never crashes, unmasked it does",
          "[rl_planner][action_mask]") {
  const std::vector<Scenario> scenes = masked_planning_scenes();
  int unmasked_crashes = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const rl::Checkpoint policy = test::untrained_policy(scenes.front(), seed);
    RlPlanner masked(policy, masked_planner_config(ActionMaskKind::Exact, 300));
    RlPlanner plain(policy, masked_planner_config(ActionMaskKind::Off, 300));
    for (const Scenario& s : scenes) {
      const PlanResult a = masked.plan(s, {});
      INFO(s.name << ": " << a.message);
      CHECK_FALSE(masked_planning_crashes(a, s, masked.env_config()));
      CHECK(a.message.find("collision") == std::string::npos);
      unmasked_crashes += masked_planning_crashes(plain.plan(s, {}), s, plain.env_config()) ? 1 : 0;
    }
  }
  CHECK(unmasked_crashes > 0);  // the test can fail
}

TEST_CASE("Masked RL planner: clearance_m keeps the rollout that far from every obstacle",
          "[rl_planner][action_mask]") {
  const std::vector<Scenario> scenes = masked_planning_scenes();
  constexpr double kClearance = 0.1;
  int close_without = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const rl::Checkpoint policy = test::untrained_policy(scenes.front(), seed);
    RlPlannerConfig config = masked_planner_config(ActionMaskKind::Exact, 300);
    RlPlanner exact(policy, config);
    config.clearance_m = kClearance;
    RlPlanner clear(policy, config);
    CHECK(clear.env_config().collision.safety_margin_m ==
          Approx(policy.env.collision.safety_margin_m + kClearance));
    for (const Scenario& s : scenes) {
      INFO(s.name);
      // The clearance checker: the env's, with the footprint grown by the clearance.
      CHECK_FALSE(masked_planning_crashes(clear.plan(s, {}), s, clear.env_config()));
      close_without += masked_planning_crashes(exact.plan(s, {}), s, clear.env_config()) ? 1 : 0;
    }
  }
  CHECK(close_without > 0);  // without it the rollouts come closer: the test can fail
  check_clearance_is_validated(masked_planner_config(ActionMaskKind::Exact, 300));
}

TEST_CASE("Masked RL planner: clearance_fallback plans without the clearance where it must",
          "[rl_planner][action_mask]") {
  // A wall 5 cm beside the start's left side (half width 1 m): no plan keeps 10 cm from it.
  const Scenario tight = masked_planning_wall_scene("tight", 4.0, 1.05, -3.0, 12.0);
  const rl::Checkpoint policy = test::untrained_policy(tight, 5);
  RlPlannerConfig config = masked_planner_config(ActionMaskKind::Exact, 200);
  config.goal_shot.enabled = config.goal_shot.exact = true;
  RlPlanner plain(policy, config);
  config.clearance_m = 0.1;
  RlPlanner strict(policy, config);
  config.clearance_fallback = true;
  RlPlanner falling_back(policy, config);
  CHECK(strict.plan(tight, {}).status == PlanStatus::StartInCollision);
  const PlanResult reference = plain.plan(tight, {});
  const PlanResult r = falling_back.plan(tight, {});
  INFO(r.message);
  CHECK(falling_back.without_clearance());
  CHECK(r.status == reference.status);
  CHECK_THAT(r.message, Catch::StartsWith("with the clearance: the start pose collides"));
  REQUIRE(r.path.size() == reference.path.size());
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    CHECK(r.path[i].pose.x == reference.path[i].pose.x);
    CHECK(r.path[i].pose.y == reference.path[i].pose.y);
  }
  // With room for it, the clearance is kept and nothing is planned twice.
  const Scenario open = masked_planning_wall_scene("open", 4.0, 3.0, -3.0, 12.0);
  const PlanResult kept = falling_back.plan(open, {});
  INFO(kept.message);
  CHECK(kept.status == PlanStatus::Success);
  CHECK_FALSE(falling_back.without_clearance());
  CHECK_FALSE(masked_planning_crashes(kept, open, strict.env_config()));
}

TEST_CASE("Masked RL planner: clearance_fallback drops a policy's own training margin too",
          "[rl_planner][action_mask]") {
  // The same tight start, for a policy trained with a 10 cm collision margin and no clearance
  // asked: its margin cannot be kept there either, and the fallback plans under the
  // evaluation's checker, as for the policy without a margin.
  const Scenario tight = masked_planning_wall_scene("tight", 4.0, 1.05, -3.0, 12.0);
  const rl::Checkpoint policy = test::untrained_policy(tight, 5);
  rl::Checkpoint wide = policy;
  wide.env.collision.safety_margin_m = 0.1;
  RlPlannerConfig config = masked_planner_config(ActionMaskKind::Exact, 200);
  config.goal_shot.enabled = config.goal_shot.exact = true;
  const PlanResult reference = RlPlanner(policy, config).plan(tight, {});
  CHECK(RlPlanner(wide, config).plan(tight, {}).status == PlanStatus::StartInCollision);
  config.clearance_fallback = true;
  RlPlanner falling_back(wide, config);
  const PlanResult r = falling_back.plan(tight, {});
  INFO(r.message);
  CHECK(falling_back.without_clearance());
  CHECK(r.status == reference.status);
  REQUIRE(r.path.size() == reference.path.size());
  for (std::size_t i = 0; i < r.path.size(); ++i)
    CHECK(r.path[i].pose.x == reference.path[i].pose.x);
}

TEST_CASE("Masked RL planner: the unmasked rollout wherever nothing is masked",
          "[rl_planner][action_mask]") {
  // Far from every obstacle the mask allows everything: both rollouts are the same, step by step.
  const Scenario open = masked_planning_wall_scene("open", 6.0, 30.0, -30.0, 30.0);
  const rl::Checkpoint policy = test::untrained_policy(open, 4);
  RlPlanner masked(policy, masked_planner_config(ActionMaskKind::Exact, 80));
  RlPlanner plain(policy, masked_planner_config(ActionMaskKind::Off, 80));
  const PlanResult a = masked.plan(open, {});
  const PlanResult b = plain.plan(open, {});
  REQUIRE(a.path.size() == b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    CHECK(a.path[i].pose.x == b.path[i].pose.x);
    CHECK(a.path[i].pose.y == b.path[i].pose.y);
    CHECK(a.path[i].pose.heading_rad == b.path[i].pose.heading_rad);
  }
}

TEST_CASE("Masked RL planner: sampled retries are masked and repeatable",
          "[rl_planner][action_mask]") {
  const std::vector<Scenario> scenes = masked_planning_scenes();
  const rl::Checkpoint policy = test::untrained_policy(scenes.front(), 8);
  RlPlannerConfig c = masked_planner_config(ActionMaskKind::Exact, 200);
  c.retry.rollouts = 3;
  c.retry.max_steps = 200;
  c.retry.selection = RolloutSelection::BestOfAll;
  RlPlanner planner(policy, c);
  for (const Scenario& s : scenes) {
    const PlanResult a = planner.plan(s, {});
    CHECK_FALSE(masked_planning_crashes(a, s, planner.env_config()));
    const PlanResult b = planner.plan(s, {});
    REQUIRE(a.path.size() == b.path.size());
    CHECK(a.path.back().pose.x == b.path.back().pose.x);
  }
}

TEST_CASE("Masked RL planner: presets and config", "[rl_planner][action_mask]") {
  CHECK(RlPlannerConfig::preset("greedy").action_mask == ActionMaskKind::Exact);
  CHECK(RlPlannerConfig::preset("unmasked").action_mask == ActionMaskKind::Off);
  CHECK(RlSearchConfig{}.action_mask == ActionMaskKind::Exact);
}

TEST_CASE("Masked safe chunks: only chunks the mask allows, best first",
          "[safety_shield][action_mask]") {
  const std::vector<Scenario> scenes = masked_planning_scenes();
  const Scenario& s = scenes.front();
  EnvConfig env_config;
  ParkingEnv env(make_worlds({s}, env_config), env_config);
  env.reset(0);
  const ActionChunkingConfig chunking;
  std::vector<float> logits(32);
  for (int i = 0; i < 32; ++i)
    logits[static_cast<std::size_t>(i)] = static_cast<float>((i * 7) % 5);
  const std::vector<int> fill(4, 0);
  for (const ActionMaskKind kind : {ActionMaskKind::Exact, ActionMaskKind::Lookahead}) {
    std::vector<SafeChunk> chunks;
    safe_chunks(env, chunking, logits.data(), 4, 8, ShieldConfig{}, 6, fill.data(), chunks, kind);
    REQUIRE(!chunks.empty());
    for (std::size_t i = 0; i < chunks.size(); ++i) {
      CHECK(chunk_allowed(env, chunking, env.lookahead_state(), chunks[i].actions.data(), 4, kind));
      if (i > 0) CHECK(chunks[i].score <= chunks[i - 1].score);
    }
  }
}

TEST_CASE("Masked rl_search: plans and its paths pass the evaluator's check",
          "[rl_search][action_mask]") {
  const std::vector<Scenario> scenes = masked_planning_scenes();
  const rl::Checkpoint policy = test::untrained_policy(scenes.front(), 2);
  RlSearchConfig c;
  c.max_expansions = 30;
  c.hybrid_fallback = false;
  RlSearch masked(policy, c);
  for (const Scenario& s : scenes) {
    PlanOptions options;
    options.time_budget_s = 30.0;
    const PlanResult r = masked.plan(s, options);
    INFO(s.name << ": " << r.message);
    CHECK(masked.last_stats().expansions >= 1);
    if (r.status == PlanStatus::Success)
      CHECK_FALSE(masked_planning_crashes(r, s, masked.env_config()));
  }
}

TEST_CASE("rl_search: clearance_m keeps every path that far, Hybrid A* without it where it must",
          "[rl_search][action_mask]") {
  const std::vector<Scenario> scenes = masked_planning_scenes();
  const rl::Checkpoint policy = rl::load_checkpoint(test::generated_scenes_policy());
  constexpr double kClearance = 0.1;
  RlSearchConfig config;
  RlSearch exact(policy, config);
  config.clearance_m = kClearance;
  RlSearch clear(policy, config);
  CHECK(clear.env_config().collision.safety_margin_m ==
        Approx(policy.env.collision.safety_margin_m + kClearance));
  int close_without = 0, kept = 0;
  for (const Scenario& s : scenes) {
    const PlanResult r = clear.plan(s, {});
    INFO(s.name << ": " << r.message);
    REQUIRE(r.status == PlanStatus::Success);  // Hybrid A* parks all five: so must the search
    if (r.message.find("without the clearance") == std::string::npos) {
      ++kept;
      CHECK_FALSE(masked_planning_crashes(r, s, clear.env_config()));
    }
    close_without += masked_planning_crashes(exact.plan(s, {}), s, clear.env_config()) ? 1 : 0;
  }
  CHECK(kept >= 3);
  CHECK(close_without > 0);  // without it the paths come closer: the test can fail

  // A start within the clearance of a wall but touching nothing: Hybrid A* plans from it.
  Scenario s = scenes.front();
  const CollisionChecker touching(s, exact.env_config().vehicle, exact.env_config().collision);
  const CollisionChecker within(s, clear.env_config().vehicle, clear.env_config().collision);
  Pose start = s.start;
  bool placed = false;
  for (int k = 0; k < 4000 && !placed; ++k) {  // slide towards the target until within
    const double t = k / 4000.0;
    start = {s.start.x + t * (s.target.x - s.start.x), s.start.y + t * (s.target.y - s.start.y),
             s.start.heading_rad};
    placed = within.collides(start) && !touching.collides(start);
  }
  if (placed) {
    s.start = start;
    const PlanResult r = clear.plan(s, {});
    INFO(r.message);
    CHECK(r.status == PlanStatus::Success);
    CHECK_THAT(r.message, Catch::Contains("the start lies within the clearance"));
  } else {
    WARN("no start within the clearance on the way to the target; that part is skipped");
  }
  check_clearance_is_validated(config);
}

TEST_CASE("RL planner: the exact goal shot ends the path on the target, clear of everything",
          "[rl_planner][goal_shot]") {
  // Targets within the shot's radius beside a wall: an untrained policy wanders, the shot parks.
  std::vector<Scenario> scenes;
  for (const Pose& target : {Pose{8.0, 3.0, 0.0}, Pose{-6.0, 2.0, 0.0}, Pose{5.0, -4.0, 1.0}}) {
    Scenario s;
    s.name = "open";
    s.start = {0.0, 0.0, 0.0};
    s.target = target;
    test::add_wall(s, {-20.0, 6.0}, {20.0, 6.0});
    scenes.push_back(s);
  }
  constexpr double kClearance = 0.1;
  int shot_ends = 0, parked_only_with_shot = 0;
  for (std::uint64_t seed : {1u, 2u}) {
    const rl::Checkpoint policy = test::untrained_policy(scenes.front(), seed);
    RlPlannerConfig config = masked_planner_config(ActionMaskKind::Exact, 300);
    config.clearance_m = kClearance;
    RlPlanner plain(policy, config);
    config.goal_shot.enabled = true;
    config.goal_shot.exact = true;
    RlPlanner shot(policy, config);
    for (const Scenario& s : scenes) {
      const PlanResult r = shot.plan(s, {});
      INFO(s.name << ": " << r.message);
      CHECK_FALSE(masked_planning_crashes(r, s, shot.env_config()));  // the clearance kept
      const bool plain_parks = plain.plan(s, {}).status == PlanStatus::Success;
      if (r.status != PlanStatus::Success) continue;
      parked_only_with_shot += plain_parks ? 0 : 1;
      if (!shot.ended_with_shot()) continue;
      ++shot_ends;
      const Pose& end = r.path.back().pose;
      CHECK(std::hypot(end.x - s.target.x, end.y - s.target.y) < 1e-6);
      CHECK(std::abs(angle_diff(end.heading_rad, s.target.heading_rad)) < 1e-6);
      for (std::size_t i = 1; i < r.path.size(); ++i) {
        const Pose& a = r.path[i - 1].pose;
        CHECK(std::hypot(r.path[i].pose.x - a.x, r.path[i].pose.y - a.y) <= 0.1 + 1e-9);
      }
    }
  }
  CHECK(shot_ends > 0);
  CHECK(parked_only_with_shot > 0);  // an untrained policy parks only by the shot: it can fail
}
