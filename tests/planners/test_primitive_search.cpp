// Primitive A*: its action sequences must drive ParkingEnv itself to the goal, step for step.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>

#include "parkbench/core/error.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/planners/primitive_search.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {
Scenario angled_slot() { return load_scenario(test::bundled_dir() / "angled_slot.json"); }

StepResult replay(const std::shared_ptr<const World>& world, const EnvConfig& env,
                  const VehicleState& start, const std::vector<int>& actions, int& steps) {
  ParkingEnv replay(WorldSet{world}, env);
  StepResult r;
  ResetOptions reset;
  reset.scenario_index = 0;
  reset.start = start.pose;
  reset.start_steer_rad = start.steer_rad;
  replay.reset(0, reset, r);
  steps = 0;
  for (int a : actions) {
    if (r.terminated || r.truncated) break;
    replay.step(&a, r);
    ++steps;
  }
  return r;
}
}  // namespace

TEST_CASE("primitive A* finds actions that ParkingEnv replays to the goal", "[primitive_search]") {
  const EnvConfig env;
  auto world = std::make_shared<const World>(angled_slot(), env);
  VehicleState start;
  start.pose = world->scenario().start;
  const PrimitiveSearchResult r = search_primitives(*world, env, start, 0, {}, 60.0);
  INFO(r.message);
  REQUIRE(r.status == PlanStatus::Success);
  REQUIRE(!r.actions.empty());
  int steps = 0;
  const StepResult end = replay(world, env, start, r.actions, steps);
  CHECK(end.info.outcome == Outcome::Goal);
  CHECK(steps == static_cast<int>(r.actions.size()));  // the goal is reached on the last action
  for (int a : r.actions) CHECK((a >= 0 && a < static_cast<int>(kNumPrimitives)));

  SECTION("deterministic") {
    const PrimitiveSearchResult again = search_primitives(*world, env, start, 0, {}, 60.0);
    CHECK(again.actions == r.actions);
    CHECK(again.expansions == r.expansions);
  }
}

TEST_CASE("primitive A* from a steered start and from the goal region", "[primitive_search]") {
  const EnvConfig env;
  auto world = std::make_shared<const World>(angled_slot(), env);
  const Pose& target = world->scenario().target;
  SECTION("one car length ahead of the target, wheels turned") {
    VehicleState start;
    start.pose = {target.x + 1.5 * std::cos(target.heading_rad),
                  target.y + 1.5 * std::sin(target.heading_rad), target.heading_rad};
    start.steer_rad = deg_to_rad(16.0);
    REQUIRE(!world->checker().collides(start.pose));
    const PrimitiveSearchResult r = search_primitives(*world, env, start, 1, {}, 60.0);
    REQUIRE(r.status == PlanStatus::Success);
    int steps = 0;
    CHECK(replay(world, env, start, r.actions, steps).info.outcome == Outcome::Goal);
    // 1.5 m straight back is 19 steps; steering back to 0 costs at most 2 more.
    CHECK(r.actions.size() <= 40);
  }
  SECTION("already at the goal: success with no action") {
    VehicleState start;
    start.pose = target;
    const PrimitiveSearchResult r = search_primitives(*world, env, start, 0, {}, 60.0);
    CHECK(r.status == PlanStatus::Success);
    CHECK(r.actions.empty());
  }
}

TEST_CASE("primitive A* rejects bad starts and configs", "[primitive_search]") {
  const EnvConfig env;
  auto world = std::make_shared<const World>(angled_slot(), env);
  VehicleState bad;
  bad.pose = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  CHECK(search_primitives(*world, env, bad, 0, {}, 1.0).status == PlanStatus::InvalidInput);
  VehicleState inside;
  const Point2 p = world->scenario().obstacle_points.front();
  inside.pose = {p.x - 1.0, p.y, 0.0};  // the point lies under the car's front half
  REQUIRE(world->checker().collides(inside.pose));
  CHECK(search_primitives(*world, env, inside, 0, {}, 1.0).status == PlanStatus::StartInCollision);

  PrimitiveSearchConfig c;
  c.heuristic_weight = 0.5;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("heuristic_weight"));
  c = {};
  c.move_repeat = 0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("move_repeat"));
  c = {};
  c.xy_resolution_m = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("xy_resolution_m"));

  VehicleState start;
  start.pose = world->scenario().start;
  c = {};
  c.max_expansions = 5;
  const PrimitiveSearchResult r = search_primitives(*world, env, start, 0, c, 60.0);
  CHECK(r.status == PlanStatus::NoPath);
  CHECK_THAT(r.message, Catch::Contains("5 expansions"));
}

TEST_CASE("PrimitiveAStar plans with the env's own path", "[primitive_search]") {
  PrimitiveAStar planner;
  CHECK(planner.name() == "primitive_astar");
  const Scenario s = angled_slot();
  const PlanResult r = planner.plan(s, {});
  INFO(r.message);
  REQUIRE(r.status == PlanStatus::Success);
  REQUIRE(r.path.size() >= 2);
  CHECK(r.path.front().pose.x == s.start.x);
  // One point per primitive step: consecutive points at most one step (0.08 m) apart.
  for (std::size_t i = 1; i < r.path.size(); ++i)
    CHECK(std::hypot(r.path[i].pose.x - r.path[i - 1].pose.x,
                     r.path[i].pose.y - r.path[i - 1].pose.y) <= 0.08 + 1e-9);
  Scenario nan = s;
  nan.start.x = std::numeric_limits<double>::quiet_NaN();
  CHECK(planner.plan(nan, {}).status == PlanStatus::InvalidInput);
}
