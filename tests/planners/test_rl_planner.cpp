// RlPlanner: runs a policy through ParkingEnv + ActionChunking and returns the trajectory.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>

#include "parkbench/planners/rl_planner.hpp"
#include "parkbench/rl/trainer.hpp"
#include "parkbench/scenario_io.hpp"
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
  REQUIRE_THROWS_WITH(RlPlanner(RlPlannerConfig {}), Catch::Contains("policy is empty"));
}
