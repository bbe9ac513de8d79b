// RlPlanner: runs a policy through ParkingEnv + ActionChunking and returns the trajectory.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <limits>

#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/rl/trainer.hpp"
#include "test_support.hpp"
#include "untrained_policy.hpp"

using namespace parkbench;
namespace fs = std::filesystem;

namespace {
Scenario bundled() {
  const auto files = test::json_files(test::bundled_dir());
  REQUIRE(!files.empty());
  return load_scenario(files.front());
}
rl::Checkpoint untrained_policy(const Scenario& s) { return test::untrained_policy(s, 5); }
}  // namespace

TEST_CASE("RlPlanner returns the policy's trajectory from the logged start", "[rl_planner]") {
  const Scenario s = bundled();
  RlPlanner planner(untrained_policy(s), 200);
  CHECK(planner.name() == "rl");
  CHECK(planner.network_config().action_heads == 4);  // h = 4 sequence chunking
  const PlanResult r = planner.plan(s, {});
  INFO(r.message);
  REQUIRE(!r.path.empty());
  CHECK(r.path.front().pose.x == s.start.x);
  CHECK(r.path.front().pose.y == s.start.y);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const double d = std::hypot(r.path[i].pose.x - r.path[i - 1].pose.x,
                                r.path[i].pose.y - r.path[i - 1].pose.y);
    CHECK(d <= 0.08 + 1e-9);  // one primitive step at most (0 for a pre-steer)
  }
  CHECK(r.time_s >= 0.0);
  if (r.status != PlanStatus::Success) {
    CHECK(r.status == PlanStatus::NoPath);
    CHECK_THAT(r.message, Catch::Contains("without reaching the goal"));
    CHECK(r.path.size() <= 201);
  }
  // Greedy actions: planning twice gives the same path.
  const PlanResult again = planner.plan(s, {});
  CHECK(again.path.size() == r.path.size());
  CHECK(again.path.back().pose.x == r.path.back().pose.x);
}

TEST_CASE("RlPlanner reports start in collision and invalid input", "[rl_planner]") {
  Scenario s = bundled();
  RlPlanner planner(untrained_policy(s), 100);
  Scenario bad = s;
  bad.start.x = std::numeric_limits<double>::quiet_NaN();
  CHECK(planner.plan(bad, {}).status == PlanStatus::InvalidInput);
  REQUIRE(!s.obstacle_points.empty());
  // The search planners' rules: a non-finite obstacle or a budget that is not positive.
  Scenario bad_obstacle = s;
  bad_obstacle.obstacle_points.back().y = std::numeric_limits<double>::infinity();
  const PlanResult obstacle = planner.plan(bad_obstacle, {});
  CHECK(obstacle.status == PlanStatus::InvalidInput);
  CHECK(obstacle.message == "non-finite start, target or obstacle coordinate");
  PlanOptions no_time;
  no_time.time_budget_s = 0.0;
  CHECK(planner.plan(s, no_time).status == PlanStatus::InvalidInput);
  Scenario blocked = s;
  blocked.start = {s.obstacle_points.front().x - 1.0, s.obstacle_points.front().y, 0.0};
  CHECK(planner.plan(blocked, {}).status == PlanStatus::StartInCollision);
}

TEST_CASE("RlPlanner loads a policy file and names bad ones", "[rl_planner]") {
  const Scenario s = bundled();
  const fs::path file = fs::temp_directory_path() / "parkbench_test_rl_planner.pbck";
  rl::save_checkpoint(file, untrained_policy(s));
  RlPlannerConfig config;
  config.policy = file.string();
  RlPlanner planner(config);
  CHECK(!planner.plan(s, {}).path.empty());
  fs::remove(file);
  REQUIRE_THROWS_WITH(RlPlanner(config), Catch::Contains("parkbench_test_rl_planner.pbck"));
  REQUIRE_THROWS_WITH(RlPlanner(RlPlannerConfig{}), Catch::Contains("policy is empty"));
}

namespace {
int pivots_of(const PlanResult& r) {
  int pivots = 0, last = 0;
  for (const PathPoint& p : r.path) {
    if (last != 0 && p.direction != last) ++pivots;
    last = p.direction;
  }
  return pivots;
}
}  // namespace

TEST_CASE("RlPlanner with several rollouts: deterministic, never worse than the greedy one",
          "[rl_planner]") {
  // Open ground, the target just beyond the goal shot's reach: a rollout that drifts towards it
  // parks, one that drifts away does not.
  std::vector<Scenario> scenes;
  for (int k = 0; k < 8; ++k) {
    const double a = 0.785 * k;
    Scenario s = test::scenario_with_points({{-30.0, 30.0}, {30.0, 30.0}, {-30.0, -30.0}});
    s.name = "open " + std::to_string(k);
    s.target = {12.5 * std::cos(a), 12.5 * std::sin(a), 0.3 * k};
    scenes.push_back(s);
  }
  int rescued = 0, improved = 0;
  for (const Scenario& s : scenes) {
    const std::string file = s.name;
    const rl::Checkpoint policy = test::untrained_policy(s, 7);
    RlPlannerConfig config;
    config.max_steps = 400;
    config.goal_shot.enabled = true;
    config.goal_shot.shot.max_pivots = 3;
    RlPlanner greedy(policy, config);
    config.retry.rollouts = 6;
    config.retry.max_steps = 400;
    RlPlanner best(policy, config);
    config.retry.selection = RolloutSelection::BestIfGreedyFails;
    RlPlanner retry(policy, config);
    config.retry.selection = RolloutSelection::FirstSuccess;
    RlPlanner first(policy, config);
    const PlanResult g = greedy.plan(s, {});
    const PlanResult b = best.plan(s, {});
    const PlanResult b_again = best.plan(s, {});
    const PlanResult r = retry.plan(s, {});
    const PlanResult f = first.plan(s, {});
    INFO(file << ": greedy " << g.message << ", best of 6 " << b.message);
    REQUIRE(b_again.path.size() == b.path.size());
    CHECK(b_again.path.back().pose.x == b.path.back().pose.x);
    CHECK(b_again.path.back().pose.heading_rad == b.path.back().pose.heading_rad);
    CHECK(best.chosen_rollout() >= 0);
    CHECK(best.chosen_rollout() < 6);
    CHECK((r.status == PlanStatus::Success) == (b.status == PlanStatus::Success));
    CHECK((f.status == PlanStatus::Success) == (b.status == PlanStatus::Success));
    if (g.status == PlanStatus::Success) {
      REQUIRE(b.status == PlanStatus::Success);
      CHECK(pivots_of(b) <= pivots_of(g));
      improved += pivots_of(b) < pivots_of(g) ? 1 : 0;
      // The other two keep a greedy success as it is.
      CHECK(retry.chosen_rollout() == 0);
      CHECK(r.path.size() == g.path.size());
      CHECK(first.chosen_rollout() == 0);
      CHECK(f.path.size() == g.path.size());
    } else {
      if (b.status != PlanStatus::Success) {
        CHECK(b.path.size() == g.path.size());  // a failure reports the greedy rollout's path
      } else {
        ++rescued;
        CHECK(best.chosen_rollout() > 0);
        // Once the greedy rollout failed, BestIfGreedyFails is BestOfAll; FirstSuccess takes
        // the earliest success, never one with fewer pivots.
        CHECK(retry.chosen_rollout() == best.chosen_rollout());
        CHECK(r.path.size() == b.path.size());
        CHECK(first.chosen_rollout() <= best.chosen_rollout());
        CHECK(pivots_of(f) >= pivots_of(b));
      }
    }
  }
  INFO("rescued " << rescued << ", fewer pivots " << improved);
  CHECK(rescued + improved > 0);  // the sampled rollouts matter somewhere
}

TEST_CASE("RlPlanner rollout and goal-shot settings are validated", "[rl_planner][config]") {
  RlPlannerConfig c;
  c.policy = "p.pbck";
  c.retry.rollouts = 0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("rollouts"));
  c = {};
  c.policy = "p.pbck";
  c.retry.temperature = 0.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("RetryConfig.temperature"));
  c.retry.temperature = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("RetryConfig.temperature"));
  c.retry.temperature = 1.0;
  c.retry.seed = -1;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("RetryConfig.seed"));
  c.retry.seed = 0;
  c.retry.max_steps = 0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("RetryConfig.max_steps"));
  c.retry.max_steps = 500;
  c.goal_shot.enabled = true;
  c.goal_shot.shot.radius_m = -1.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("radius_m"));
  c.goal_shot.shot.radius_m = 12.0;
  c.goal_shot.shot.candidates = 0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("candidates"));
  c.goal_shot.shot.candidates = 8;
  c.goal_shot.shot.max_pivots = -2;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("max_pivots"));
  c.goal_shot.shot.max_pivots = 1;
  CHECK_NOTHROW(c.validate());
  c.goal_shot.finish_m = 3.0;  // the end is driven again on the exact shot only
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("finish_m") && Catch::Contains("exact"));
  c.goal_shot.exact = true;
  CHECK_NOTHROW(c.validate());
  c.goal_shot.finish_m = -1.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("finish_m"));
  c.goal_shot.finish_m = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("finish_m"));
}

TEST_CASE("RlPlanner stop_greedy_loops ends a circling greedy rollout early", "[rl_planner]") {
  // A box just larger than the car, the target far outside: the shield keeps the car safe, so
  // the greedy rollout can only shuffle in place until the step limit.
  Scenario s = test::scenario_with_points({});
  s.target = {-30.0, 0.0, 0.0};
  for (double x = -1.4; x <= 4.2; x += 0.1) {
    s.obstacle_points.push_back({x, -1.5});
    s.obstacle_points.push_back({x, 1.5});
  }
  for (double y = -1.5; y <= 1.5; y += 0.1) {
    s.obstacle_points.push_back({-1.4, y});
    s.obstacle_points.push_back({4.2, y});
  }
  const rl::Checkpoint policy = test::untrained_policy(s, 5);
  RlPlannerConfig config;
  config.shield.enabled = true;
  config.retry.rollouts = 2;
  config.retry.max_steps = 50;
  RlPlanner circling(policy, config);
  config.retry.stop_greedy_loops = true;
  RlPlanner stopped(policy, config);
  const PlanResult a = circling.plan(s, {});
  const PlanResult b = stopped.plan(s, {});
  REQUIRE(a.status == PlanStatus::NoPath);
  REQUIRE(b.status == PlanStatus::NoPath);
  CHECK_THAT(b.message, Catch::Contains("a loop"));
  CHECK(b.path.size() < a.path.size());
  // The path it reports is the greedy one's up to the loop: a prefix of the full rollout.
  for (std::size_t i = 0; i < b.path.size(); ++i) {
    CHECK(b.path[i].pose.x == a.path[i].pose.x);
    CHECK(b.path[i].pose.y == a.path[i].pose.y);
  }
}
