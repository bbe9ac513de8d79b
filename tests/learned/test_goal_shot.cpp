// Goal shot: the primitives it drives with, the steps it emits for a Reeds-Shepp path, and that
// what it returns really reaches the goal when replayed with ParkingEnv::step().
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/learned/goal_shot.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "test_support.hpp"
#include "untrained_policy.hpp"

using namespace parkbench;

namespace {

// Open ground with one far wall (an empty obstacle list is not a scene), start at the origin.
Scenario open_scene(const Pose& target) {
  Scenario s;
  s.name = "open";
  s.start = {0.0, 0.0, 0.0};
  s.target = target;
  test::add_wall(s, {-20.0, 25.0}, {20.0, 25.0});
  return s;
}

// open_scene with the target walled in all round: every path to it crosses a wall.
Scenario walled_in_scene() {
  Scenario s = open_scene({7.0, 0.0, 0.0});
  const Point2 c = geometric_center(s.target, VehicleParams{});
  test::add_wall(s, {c.x - 3.5, c.y - 1.8}, {c.x + 3.5, c.y - 1.8});
  test::add_wall(s, {c.x + 3.5, c.y - 1.8}, {c.x + 3.5, c.y + 1.8});
  test::add_wall(s, {c.x + 3.5, c.y + 1.8}, {c.x - 3.5, c.y + 1.8});
  test::add_wall(s, {c.x - 3.5, c.y + 1.8}, {c.x - 3.5, c.y - 1.8});
  return s;
}

ParkingEnv env_at_start(const Scenario& s) {
  ParkingEnv env(make_worlds({s}, EnvConfig{}), EnvConfig{});
  StepResult r;
  env.reset(0, {}, r);
  return env;
}

struct Replay {
  Outcome outcome{Outcome::Running};
  int pivots{0};
  bool crashed{false};
};

// The shot's steps through the env's own step(), as the planner executes them.
Replay replay(ParkingEnv env, const std::vector<int>& actions) {
  Replay out;
  StepResult r;
  for (const int a : actions) {
    env.step(&a, r);
    out.crashed |= r.info.outcome == Outcome::Collision || r.info.outcome == Outcome::OutOfBounds;
    if (r.terminated || r.truncated) break;
  }
  out.outcome = r.info.outcome;
  out.pivots = r.info.pivots;
  return out;
}

}  // namespace

TEST_CASE("Goal shot finds its primitives by what they do", "[goal_shot]") {
  const auto p = find_shot_primitives(ActionSet{});
  REQUIRE(p.has_value());
  CHECK(p->forward == 1);
  CHECK(p->reverse == 4);
  CHECK(p->steer_left == 7);
  CHECK(p->steer_right == 6);
  CHECK(p->step_m == Approx(0.08));
  CHECK(p->steer_step_rad == Approx(deg_to_rad(8.0)));
  ActionSet no_presteer;
  no_presteer.primitives[6].speed_mps = 0.8;
  no_presteer.primitives[7].speed_mps = 0.8;
  CHECK_FALSE(find_shot_primitives(no_presteer).has_value());
  ActionSet uneven;  // reverse covers a different distance than forward
  uneven.primitives[4].speed_mps = -0.4;
  CHECK_FALSE(find_shot_primitives(uneven).has_value());
}

TEST_CASE("Goal shot: steps of a path and the pivots it adds", "[goal_shot]") {
  const ShotPrimitives p = *find_shot_primitives(ActionSet{});
  const VehicleParams vehicle;
  rs::Path path;
  path.count = 3;
  path.segments[0] = {rs::SegmentType::Left, 1.03};      // 12.9 -> 13 steps
  path.segments[1] = {rs::SegmentType::Straight, -0.5};  // 6.25 -> 6 steps
  path.segments[2] = {rs::SegmentType::Right, 0.01};     // rounds to 0: still one step
  std::vector<int> steps;
  shot_actions(path, vehicle.max_steer_rad, deg_to_rad(-16.0), p, vehicle, steps);
  std::vector<int> expected(6, 7);         // -16 deg -> +32 deg: six steps left
  expected.insert(expected.end(), 13, 1);  // hold, forward
  expected.insert(expected.end(), 4, 6);   // +32 -> 0
  expected.insert(expected.end(), 6, 4);   // hold, reverse
  expected.insert(expected.end(), 4, 6);   // 0 -> -32
  expected.push_back(1);
  CHECK(steps == expected);
  // A narrower arc: +-24 deg.
  shot_actions(path, deg_to_rad(24.0), 0.0, p, vehicle, steps);
  CHECK(std::count(steps.begin(), steps.begin() + 3, 7) == 3);
  CHECK(steps[3] == 1);

  CHECK(shot_pivots(path, 0) == 2);
  CHECK(shot_pivots(path, 1) == 2);
  CHECK(shot_pivots(path, -1) == 3);
  CHECK(shot_pivots(rs::Path{}, 1) == 0);
}

TEST_CASE("Goal shot reaches the goal in open ground, replayed by step()", "[goal_shot]") {
  const ShotPrimitives p = *find_shot_primitives(ActionSet{});
  const Pose targets[] = {{6.0, 2.5, 0.3}, {-5.0, 3.0, 0.0}, {4.0, -4.0, -1.2}, {-3.0, -6.0, 2.8}};
  for (const Pose& target : targets) {
    const Scenario s = open_scene(target);
    const ParkingEnv env = env_at_start(s);
    for (const int max_pivots : {0, 1, 3}) {
      GoalShotConfig config;
      config.max_pivots = max_pivots;
      std::vector<int> steps;
      INFO("target " << target.x << ", " << target.y << ", max pivots " << max_pivots);
      if (!goal_shot(env, p, config, steps)) {
        CHECK(max_pivots < 3);  // with three cusps allowed every target here is reachable
        continue;
      }
      const Replay r = replay(env, steps);
      CHECK(r.outcome == Outcome::Goal);
      CHECK_FALSE(r.crashed);
      CHECK(r.pivots <= max_pivots);
    }
  }
}

TEST_CASE("Goal shot refuses far targets and blocked ones", "[goal_shot]") {
  const ShotPrimitives p = *find_shot_primitives(ActionSet{});
  std::vector<int> steps;
  GoalShotConfig config;
  config.max_pivots = 3;
  {  // farther than the radius
    const Scenario s = open_scene({14.0, 0.0, 0.0});
    CHECK_FALSE(goal_shot(env_at_start(s), p, config, steps));
    config.radius_m = 20.0;
    CHECK(goal_shot(env_at_start(s), p, config, steps));
    config.radius_m = 12.0;
  }
  {  // the target is walled in: every candidate crashes
    const Scenario s = walled_in_scene();
    config.candidates = 48;
    CHECK_FALSE(goal_shot(env_at_start(s), p, config, steps));
  }
}

TEST_CASE("Goal shot from the target pose itself: one standstill step, no empty word",
          "[goal_shot]") {
  // Regression: start == target gave a zero-length Reeds-Shepp word, no steps, and
  // out.back() of an empty vector (SIGSEGV in --preset shielded_shot / retry).
  const ShotPrimitives p = *find_shot_primitives(ActionSet{});
  Scenario s = open_scene({0.0, 0.0, 0.0});
  s.target = s.start;
  const ParkingEnv env = env_at_start(s);
  std::vector<int> steps;
  REQUIRE(goal_shot(env, p, GoalShotConfig{}, steps));
  REQUIRE(steps.size() == 1);
  CHECK(env.config().actions.control(static_cast<std::size_t>(steps.front())).ds_m == 0.0);
  CHECK(replay(env, steps).outcome == Outcome::Goal);
}

TEST_CASE("RlPlanner presets with the goal shot succeed when start == target",
          "[goal_shot][rl_planner]") {
  Scenario s = open_scene({6.0, 2.0, 0.2});
  s.start = s.target;
  const rl::Checkpoint policy = test::untrained_policy(s, 3);
  for (const std::string& name : RlPlannerConfig::preset_names()) {
    INFO("preset " << name);
    RlPlannerConfig config = RlPlannerConfig::preset(name);
    config.max_steps = 50;
    RlPlanner planner(policy, config);
    const PlanResult r = planner.plan(s, {});
    INFO(r.message);
    REQUIRE(!r.path.empty());
    CHECK(r.path.front().pose.x == s.start.x);
    if (config.goal_shot.enabled) {
      CHECK(r.status == PlanStatus::Success);
      CHECK(planner.ended_with_shot());
      CHECK(r.path.back().pose.x == s.target.x);
      CHECK(r.path.back().pose.y == s.target.y);
    }
  }
}

TEST_CASE("Goal shot config is validated", "[goal_shot][config]") {
  GoalShotConfig c;
  c.radius_m = 0.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("radius_m"));
  c.radius_m = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("radius_m"));
  c = {};
  c.candidates = 0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("candidates"));
  c = {};
  c.steer_levels = 0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("steer_levels"));
  c = {};
  c.max_pivots = -1;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("max_pivots"));
}

TEST_CASE("RlPlanner with the goal shot parks an untrained policy near the target",
          "[goal_shot][rl_planner]") {
  const Scenario s = open_scene({6.0, 2.0, 0.2});
  const rl::Checkpoint policy = test::untrained_policy(s, 3);
  RlPlannerConfig config;
  config.max_steps = 300;
  RlPlanner plain(policy, config);
  CHECK(plain.plan(s, {}).status != PlanStatus::Success);  // the untrained policy alone does not
  config.goal_shot.enabled = true;
  RlPlanner shot(policy, config);
  const PlanResult r = shot.plan(s, {});
  REQUIRE(r.status == PlanStatus::Success);
  CHECK(shot.ended_with_shot());
  const VehicleParams vehicle;
  CHECK(std::hypot(
            geometric_center(r.path.back().pose, vehicle).x - geometric_center(s.target, vehicle).x,
            geometric_center(r.path.back().pose, vehicle).y -
                geometric_center(s.target, vehicle).y) <= 0.2);
  // An action set without standstill steering cannot shoot: a clear error at construction.
  rl::Checkpoint odd = policy;
  odd.env.actions.primitives[6].speed_mps = 0.8;
  odd.env.actions.primitives[7].speed_mps = 0.8;
  REQUIRE_THROWS_WITH(RlPlanner(odd, config), Catch::Contains("goal_shot"));
}

TEST_CASE("Goal shot margin: the shot keeps its distance from obstacles", "[goal_shot]") {
  // Straight ahead to the target, a wall 0.2 m beside the car's flank all the way.
  Scenario s = open_scene({8.0, 0.0, 0.0});
  test::add_wall(s, {-2.0, 1.2}, {14.0, 1.2});
  const ShotPrimitives p = *find_shot_primitives(ActionSet{});
  const ParkingEnv env = env_at_start(s);
  std::vector<int> steps;
  REQUIRE(goal_shot(env, p, {}, steps));
  CHECK(replay(env, steps).outcome == Outcome::Goal);
  EnvConfig wide;
  wide.collision.safety_margin_m = 0.5;
  const ParkingEnv margin_env(make_worlds({s}, wide), wide);
  CHECK_FALSE(goal_shot(margin_env, env.lookahead_state(), p, {}, steps));

  // Through the planner: the same scene, an untrained policy, the shot with and without margin.
  const rl::Checkpoint policy = test::untrained_policy(s, 3);
  RlPlannerConfig config;
  config.max_steps = 100;
  config.goal_shot.enabled = true;
  RlPlanner tight(policy, config);
  REQUIRE(tight.plan(s, {}).status == PlanStatus::Success);
  CHECK(tight.ended_with_shot());
  config.goal_shot.margin_m = 0.5;
  RlPlanner careful(policy, config);
  careful.plan(s, {});
  CHECK_FALSE(careful.ended_with_shot());
  config.goal_shot.margin_m = 1.5;
  config.policy = "p.pbck";
  REQUIRE_THROWS_WITH(config.validate(), Catch::Contains("RlGoalShotConfig.margin_m"));
}

TEST_CASE("Exact goal shot: the cheapest free Reeds-Shepp path, as brute force finds it",
          "[goal_shot]") {
  const VehicleParams car;
  const HybridAStarConfig costs;
  const double radius = car.min_turning_radius();
  // Open ground, and the same with a wall across the straight way to each target.
  const Pose targets[] = {{6.0, 2.5, 0.3}, {-5.0, 3.0, 0.0}, {4.0, -4.0, -1.2}, {-3.0, -6.0, 2.8}};
  int found = 0, none = 0;
  for (const bool walled : {false, true}) {
    for (const Pose& target : targets) {
      Scenario s = open_scene(target);
      if (walled)
        test::add_wall(s, {0.5 * target.x - 1.0, 0.5 * target.y - 3.0},
                       {0.5 * target.x + 1.0, 0.5 * target.y + 3.0});
      const CollisionChecker checker(s, car);
      LookaheadState from;
      from.vehicle.pose = s.start;
      for (const int max_pivots : {0, 1, 3}) {
        INFO("target " << target.x << ", " << target.y << (walled ? ", walled" : "")
                       << ", max pivots " << max_pivots);
        // Brute force: every candidate within max_pivots, sampled as interpolate samples it.
        double best = std::numeric_limits<double>::infinity();
        for (const rs::Path& p : rs::all_paths(s.start, target, radius)) {
          if (shot_pivots(p, 0) > max_pivots) continue;
          bool free = true;
          for (const PathPoint& q : rs::interpolate(p, s.start, radius, costs.path_step_m))
            free = free && !checker.collides(q.pose);
          if (free) best = std::min(best, detail::rs_path_cost(p, costs));
        }
        const std::optional<rs::Path> shot =
            exact_goal_shot(from, target, car, max_pivots, costs, checker);
        REQUIRE(shot.has_value() == std::isfinite(best));
        if (!shot) {
          ++none;
          continue;
        }
        ++found;
        CHECK(detail::rs_path_cost(*shot, costs) == Approx(best).epsilon(1e-12));
        CHECK(shot_pivots(*shot, 0) <= max_pivots);
        const Pose end = rs::end_pose(*shot, s.start, radius);
        CHECK(std::hypot(end.x - target.x, end.y - target.y) < 1e-6);
        CHECK(std::abs(normalize_angle(end.heading_rad - target.heading_rad)) < 1e-6);
      }
    }
  }
  CHECK(found >= 8);  // both answers occur, so the comparison is not empty
  CHECK(none >= 1);
}

TEST_CASE("Exact goal shot: a walled-in target has none", "[goal_shot]") {
  const Scenario s = walled_in_scene();
  LookaheadState from;
  from.vehicle.pose = s.start;
  CHECK_FALSE(exact_goal_shot(from, s.target, VehicleParams{}, 9, HybridAStarConfig{},
                              CollisionChecker(s, VehicleParams{})));
}

TEST_CASE("finish_on_target ends a path inside the tolerance on the target exactly",
          "[goal_shot]") {
  // A straight drive along x that stops 0.1 m left of the target, turned 2 degrees.
  const Pose target{12.0, 0.0, 0.0};
  const Scenario s = open_scene(target);
  const VehicleParams car;
  const CollisionChecker checker(s, car);
  const HybridAStarConfig costs;
  std::vector<PathPoint> path;
  for (int k = 0; k <= 120; ++k) {
    const double t = k / 120.0;
    path.push_back({{t * 11.95, 0.1 * t, deg_to_rad(2.0) * t}, 0.0, 1});
  }
  SECTION("from the latest pose that has a shot, the prefix kept as it was") {
    std::vector<PathPoint> finished = path;
    REQUIRE(finish_on_target(finished, target, 5.0, car, 1, costs, checker));
    const Pose& end = finished.back().pose;
    CHECK(end.x == Approx(target.x).margin(1e-6));
    CHECK(end.y == Approx(target.y).margin(1e-6));
    CHECK(std::abs(angle_diff(end.heading_rad, target.heading_rad)) < 1e-6);
    // The cut lies within 5 m of the end, and what comes before it is the path as driven.
    std::size_t kept = 0;
    while (kept < path.size() && finished[kept].pose.x == path[kept].pose.x &&
           finished[kept].pose.y == path[kept].pose.y)
      ++kept;
    CHECK(kept >= 60);  // 11.95 m / 120 steps: at most 5 m driven again
    CHECK(kept < path.size());
    for (const PathPoint& p : finished) CHECK_FALSE(checker.collides(p.pose));
  }
  SECTION("no pose close enough, or a target that collides: the path stays as it was") {
    std::vector<PathPoint> same = path;
    CHECK_FALSE(finish_on_target(same, target, 0.0, car, 1, costs, checker));
    CHECK(same.size() == path.size());
    Scenario blocked_scene = s;  // a post through the middle of the target's footprint
    const Point2 c = geometric_center(target, car);
    test::add_wall(blocked_scene, {c.x, c.y - 0.2}, {c.x, c.y + 0.2});
    std::vector<PathPoint> blocked = path;
    CHECK_FALSE(finish_on_target(blocked, target, 5.0, car, 1, costs,
                                 CollisionChecker(blocked_scene, car)));
    CHECK(blocked.size() == path.size());
    CHECK(blocked.back().pose.x == path.back().pose.x);
  }
  SECTION("a path on the target already is left alone") {
    std::vector<PathPoint> on = path;
    on.back().pose = target;
    CHECK_FALSE(finish_on_target(on, target, 5.0, car, 1, costs, checker));
  }
}
