// RlSearch: policy-guided best-first search over the policy's chunks, then Hybrid A*.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "parkbench/core/collision.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/learned/rl_search.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "test_support.hpp"
#include "untrained_policy.hpp"

using namespace parkbench;

namespace {

const rl::Checkpoint& trained_policy() {
  static const rl::Checkpoint policy = rl::load_checkpoint(test::generated_scenes_policy());
  return policy;
}

//! The evaluation's verdict, recomputed here (tests/eval checks the evaluator itself): the path
//! starts at the start, its steps are at most 0.1 m, no pose collides with any obstacle, and the
//! last pose is within 0.2 m (geometric centre) and 3 degrees of the target.
bool evaluation_accepts(const Scenario& s, const PlanResult& r) {
  if (r.status != PlanStatus::Success || r.path.empty()) return false;
  const VehicleParams car;
  const CollisionChecker checker(s, car);
  if (r.path.front().pose.x != s.start.x || r.path.front().pose.y != s.start.y) return false;
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    if (checker.collides(r.path[i].pose)) return false;
    if (i > 0 && std::hypot(r.path[i].pose.x - r.path[i - 1].pose.x,
                            r.path[i].pose.y - r.path[i - 1].pose.y) > 0.1 + 1e-9)
      return false;
  }
  const Pose& end = r.path.back().pose;
  const Point2 a = geometric_center(end, car), b = geometric_center(s.target, car);
  return std::hypot(a.x - b.x, a.y - b.y) <= 0.2 &&
         std::abs(angle_diff(end.heading_rad, s.target.heading_rad)) <= deg_to_rad(3.0);
}

RlSearchConfig tree_only() {
  RlSearchConfig c;
  c.hybrid_fallback = false;
  return c;
}

//! A bay 2.8 m wide and 6 m deep, open towards -x, the car parked in it; walls around at 12 m.
Scenario small_bay() {
  Scenario s;
  s.name = "small_bay";
  s.target = {0.0, 0.0, 0.0};
  test::add_wall(s, {-1.5, 1.4}, {4.5, 1.4});
  test::add_wall(s, {-1.5, -1.4}, {4.5, -1.4});
  test::add_wall(s, {4.5, -1.4}, {4.5, 1.4});
  test::add_wall(s, {-12.0, -12.0}, {-12.0, 12.0});
  test::add_wall(s, {-12.0, 12.0}, {12.0, 12.0});
  test::add_wall(s, {-12.0, -12.0}, {12.0, -12.0});
  return s;
}

//! Is the goal reachable within `depth` chunks, each one primitive held for the whole chunk (the
//! lattice children of the search)? Exhaustive: every sequence is simulated by the env's rules.
bool brute_force_reaches(const ParkingEnv& env, const ActionChunkingConfig& chunking,
                         const LookaheadState& from, int depth, int heads) {
  if (depth == 0) return false;
  for (int primitive = 0; primitive < static_cast<int>(kNumPrimitives); ++primitive) {
    const std::vector<int> chunk(static_cast<std::size_t>(heads), primitive);
    LookaheadState end;
    const Outcome outcome = simulate_chunk(env, chunking, from, chunk.data(), heads, end);
    if (outcome == Outcome::Goal) return true;
    if (outcome == Outcome::Running && brute_force_reaches(env, chunking, end, depth - 1, heads))
      return true;
  }
  return false;
}

}  // namespace

TEST_CASE("RlSearchConfig: every bad field is named with its value", "[rl_search]") {
  RlSearchConfig c;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("policy is empty"));
  c.policy = "p.pbck";
  CHECK_NOTHROW(c.validate());
  auto bad = [&](auto change, const char* expected) {
    RlSearchConfig d = c;
    change(d);
    CHECK_THROWS_WITH(d.validate(), Catch::Contains(expected));
  };
  bad([](RlSearchConfig& d) { d.children = 0; }, "RlSearchConfig.children = 0");
  bad([](RlSearchConfig& d) { d.batch = 0; }, "RlSearchConfig.batch = 0");
  bad([](RlSearchConfig& d) { d.max_expansions = 0; }, "RlSearchConfig.max_expansions = 0");
  bad([](RlSearchConfig& d) { d.max_steps = -1; }, "RlSearchConfig.max_steps = -1");
  bad([](RlSearchConfig& d) { d.prior_weight = std::nan(""); }, "RlSearchConfig.prior_weight");
  bad([](RlSearchConfig& d) { d.value_weight = -1.0; }, "RlSearchConfig.value_weight = -1");
  bad([](RlSearchConfig& d) { d.xy_resolution_m = 0.0; }, "RlSearchConfig.xy_resolution_m = 0");
  bad([](RlSearchConfig& d) { d.yaw_resolution_deg = 100.0; }, "yaw_resolution_deg = 100");
  bad([](RlSearchConfig& d) { d.shot_spacing_m = -2.0; }, "shot_spacing_m = -2");
  bad([](RlSearchConfig& d) { d.search_fallback.xy_resolution_m = -1.0; }, "xy_resolution_m");
  CHECK(RlSearchConfig::preset_names() == std::vector<std::string>{"default", "clearance"});
  CHECK(RlSearchConfig::preset("clearance").clearance_m == 0.03);
  CHECK(RlSearchConfig::preset("default").clearance_m == 0.0);
  CHECK_THROWS_WITH(RlSearchConfig::preset("nope"), Catch::Contains("known: default, clearance"));
  RlSearchConfig missing;
  missing.policy = "no/such.pbck";
  CHECK_THROWS_WITH(RlSearch(missing), Catch::Contains("no/such.pbck"));
}

TEST_CASE("rl_search parks in the bundled scenes, and every path passes the evaluation's check",
          "[rl_search]") {
  const std::vector<Scenario> scenes = load_scenario_dir(test::bundled_dir());
  REQUIRE(scenes.size() == 5);
  RlSearch with_fallback(trained_policy(), RlSearchConfig{});
  RlSearch tree(trained_policy(), tree_only());
  CHECK(with_fallback.name() == "rl_search");
  int by_tree = 0;
  for (const Scenario& s : scenes) {
    INFO(s.name);
    const PlanResult full = with_fallback.plan(s, {});
    INFO(full.message);
    CHECK(evaluation_accepts(s, full));  // Hybrid A* parks in all five; so must the search
    const PlanResult own = tree.plan(s, {});
    if (own.status == PlanStatus::Success) {
      ++by_tree;
      CHECK(evaluation_accepts(s, own));
      CHECK(tree.last_stats().expansions >= 1);
      CHECK_FALSE(tree.last_stats().by_fallback);
    } else {
      CHECK(own.status == PlanStatus::NoPath);
      CHECK_THAT(own.message, Catch::Contains("no path in the policy's tree"));
      CHECK(own.path.empty());
    }
  }
  CHECK(by_tree >= 3);  // the policy's tree alone, without Hybrid A*
}

TEST_CASE("rl_search and Hybrid A* report the nodes they expanded", "[rl_search]") {
  const Scenario s = load_scenario(test::bundled_dir() / "narrow_aisle.json");
  RlSearch tree(trained_policy(), tree_only());
  const PlanResult own = tree.plan(s, {});
  CHECK(own.expanded.size() == tree.last_stats().expansions);
  REQUIRE(!own.expanded.empty());
  CHECK(own.expanded.front().x == s.start.x);  // the root: the start
  HybridAStar astar;
  const PlanResult searched = astar.plan(s, {});
  CHECK(searched.expanded.size() == astar.last_stats().expansions);
  RlSearchConfig hand_over = tree_only();
  hand_over.hybrid_fallback = true;
  hand_over.max_expansions = 1;  // one expansion of the tree, then Hybrid A*
  hand_over.goal_shot.enabled = false;
  RlSearch both(trained_policy(), hand_over);
  const PlanResult joined = both.plan(s, {});
  CHECK(joined.status == PlanStatus::Success);
  CHECK(both.last_stats().by_fallback);
  CHECK(joined.expanded.size() == 1 + both.last_stats().fallback_expansions);
  CHECK_THAT(joined.message, Catch::Contains("then Hybrid A*"));
}

TEST_CASE("rl_search: the same scene twice gives the same path, bit for bit", "[rl_search]") {
  const std::vector<Scenario> scenes = load_scenario_dir(test::bundled_dir());
  for (int batch : {1, 4}) {
    RlSearchConfig c = tree_only();
    c.batch = batch;
    RlSearch search(trained_policy(), c);
    for (const Scenario& s : scenes) {
      INFO(s.name << ", batch " << batch);
      const PlanResult a = search.plan(s, {});
      const std::size_t expansions = search.last_stats().expansions;
      const PlanResult b = search.plan(s, {});
      CHECK(a.status == b.status);
      CHECK(search.last_stats().expansions == expansions);
      REQUIRE(a.path.size() == b.path.size());
      for (std::size_t i = 0; i < a.path.size(); ++i) {
        CHECK(a.path[i].pose.x == b.path[i].pose.x);
        CHECK(a.path[i].pose.heading_rad == b.path[i].pose.heading_rad);
      }
    }
  }
}

TEST_CASE("rl_search finds a path wherever a brute-force search over its lattice finds one",
          "[rl_search]") {
  // An untrained policy: completeness must not depend on a good prior. Levin order, whose depth
  // term makes the search complete over its tree; the duplicate grid at its finest, so that only
  // truly repeated states are pruned.
  const Scenario bay = small_bay();
  const rl::Checkpoint policy = test::untrained_policy(bay, 3);
  RlSearchConfig c = tree_only();
  c.order = SearchOrder::Levin;
  c.goal_shot.enabled = false;
  c.max_expansions = 200000;
  c.xy_resolution_m = 0.01;
  c.yaw_resolution_deg = 0.1;
  RlSearch search(policy, c);
  const int heads = search.network_config().action_heads;
  ActionChunkingConfig chunking;  // the untrained policy's: h = 4, sequence
  Rng rng(17);
  int reachable = 0, found = 0;
  for (int trial = 0; trial < 24; ++trial) {
    Scenario s = bay;
    s.start = {rng.uniform(-1.2, 0.6), rng.uniform(-0.15, 0.15), deg_to_rad(rng.uniform(-6, 6))};
    const auto world = std::make_shared<const World>(s, search.env_config());
    if (world->checker().collides(s.start)) continue;
    ParkingEnv env(WorldSet{world}, search.env_config());
    StepResult r;
    ResetOptions reset;
    reset.start = s.start;
    env.reset(0, reset, r);
    if (r.terminated) continue;  // already parked
    const bool brute = brute_force_reaches(env, chunking, env.lookahead_state(), 3, heads);
    const PlanResult plan = search.plan(s, {});
    INFO("trial " << trial << ": start " << s.start.x << ", " << s.start.y << "; " << plan.message);
    if (brute) {
      ++reachable;
      CHECK(plan.status == PlanStatus::Success);
    }
    if (plan.status == PlanStatus::Success) {
      ++found;
      CHECK(evaluation_accepts(s, plan));
    }
  }
  CHECK(reachable >= 5);  // the comparison is not empty
  CHECK(found >= reachable);
}

TEST_CASE("rl_search: the policy's prior cuts the expansions against a uniform prior",
          "[rl_search]") {
  const std::vector<Scenario> scenes = load_scenario_dir(test::bundled_dir());
  RlSearchConfig learned = tree_only(), uniform = tree_only();
  learned.max_expansions = uniform.max_expansions = 3000;
  uniform.prior_weight = 0.0;
  RlSearch with_prior(trained_policy(), learned), without(trained_policy(), uniform);
  // Both searches end at the expansion cap, never at a deadline: the sanitizer build runs the
  // uniform search five times slower, and a clock would then decide the count.
  PlanOptions unhurried;
  unhurried.time_budget_s = 1e6;
  std::size_t prior_expansions = 0, uniform_expansions = 0;
  int prior_found = 0, uniform_found = 0;
  for (const Scenario& s : scenes) {
    prior_found += with_prior.plan(s, unhurried).status == PlanStatus::Success;
    prior_expansions += with_prior.last_stats().expansions;
    uniform_found += without.plan(s, unhurried).status == PlanStatus::Success;
    uniform_expansions += without.last_stats().expansions;
  }
  INFO("prior: " << prior_found << " found, " << prior_expansions << " expansions; uniform: "
                 << uniform_found << " found, " << uniform_expansions << " expansions");
  CHECK(prior_found >= uniform_found);
  CHECK(prior_expansions * 5 <= uniform_expansions);
}

TEST_CASE("rl_search: bad input, a blocked start and an exhausted budget", "[rl_search]") {
  const Scenario s = load_scenario_dir(test::bundled_dir()).front();
  RlSearch search(trained_policy(), RlSearchConfig{});
  Scenario nan = s;
  nan.start.y = std::numeric_limits<double>::quiet_NaN();
  CHECK(search.plan(nan, {}).status == PlanStatus::InvalidInput);
  Scenario bad_obstacle = s;
  bad_obstacle.obstacles.front().nodes.front().x = std::numeric_limits<double>::quiet_NaN();
  CHECK(search.plan(bad_obstacle, {}).status == PlanStatus::InvalidInput);
  PlanOptions no_time;
  no_time.time_budget_s = -1.0;
  CHECK(search.plan(s, no_time).status == PlanStatus::InvalidInput);
  Scenario blocked = s;
  blocked.start = {s.obstacle_points.front().x, s.obstacle_points.front().y, 0.0};
  CHECK(search.plan(blocked, {}).status == PlanStatus::StartInCollision);
  PlanOptions none;
  none.time_budget_s = 1e-9;
  const PlanResult late = search.plan(s, none);
  CHECK(late.status == PlanStatus::Timeout);
  CHECK(late.path.empty());
}

TEST_CASE("A policy that observes the action mask cannot plan with the mask off",
          "[rl_search][rl_planner]") {
  rl::Checkpoint policy = test::untrained_policy(small_bay(), 3);
  policy.env.observation.action_mask_features = true;
  const char* why =
      ".action_mask = off: the policy observes the action mask "
      "(observation.action_mask_features), so it needs one (exact or lookahead)";
  RlSearchConfig search;
  search.action_mask = ActionMaskKind::Off;
  REQUIRE_THROWS_WITH(RlSearch(policy, search), "[parkbench] RlSearchConfig" + std::string(why));
  RlPlannerConfig planner;
  planner.action_mask = ActionMaskKind::Off;
  REQUIRE_THROWS_WITH(RlPlanner(policy, planner), "[parkbench] RlPlannerConfig" + std::string(why));
}
