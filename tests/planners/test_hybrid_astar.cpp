// Hybrid A* on tiny scenarios built in code, its heuristic against hand values, and its config.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "hybrid_astar_scenes.hpp"
#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/planners/holonomic_heuristic.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "test_support.hpp"

using namespace parkbench;

using test::tiny::add_wall;
using test::tiny::check_path;
using test::tiny::open_space;
using test::tiny::pivots;

TEST_CASE("Hybrid A* drives straight ahead in open space", "[hybrid_astar]") {
  const Scenario s = open_space({10.0, 0.0, 0.0});
  HybridAStar planner;
  const PlanResult r = planner.plan(s, {});
  check_path(s, r);
  CHECK(pivots(r) == 0);
  CHECK(r.path.back().direction == 1);
  CHECK(r.time_s > 0.0);
  CHECK(planner.last_stats().expansions == 1);  // the first Reeds-Shepp shot succeeds
}

TEST_CASE("Hybrid A* reverses to a goal behind the car", "[hybrid_astar]") {
  const Scenario s = open_space({-8.0, 1.0, 0.0});
  HybridAStar planner;
  const PlanResult r = planner.plan(s, {});
  check_path(s, r);
  bool reverses = false;
  for (const PathPoint& p : r.path) reverses = reverses || p.direction < 0;
  CHECK(reverses);
}

TEST_CASE("Hybrid A* detours around a wall", "[hybrid_astar]") {
  Scenario s = open_space({16.0, 0.0, 0.0});
  add_wall(s, {8.0, -2.0}, {8.0, 2.0});
  HybridAStarConfig config;
  config.grid_margin_cells = 16;  // room beside the wall
  HybridAStar planner(config);
  const PlanResult r = planner.plan(s, {});
  INFO(r.message);
  check_path(s, r);
  double max_offset = 0.0;  // the straight line is blocked, so the path must swerve
  for (const PathPoint& p : r.path) max_offset = std::max(max_offset, std::abs(p.pose.y));
  CHECK(max_offset > 1.5);
}

TEST_CASE("Hybrid A* stops at its expansion budget", "[hybrid_astar]") {
  // Walled in: the unlimited search exhausts its open list; a budget stops it earlier.
  Scenario s = open_space({15.0, 0.0, 0.0});
  add_wall(s, {-2.0, -1.5}, {5.0, -1.5});
  add_wall(s, {5.0, -1.5}, {5.0, 1.5});
  add_wall(s, {5.0, 1.5}, {-2.0, 1.5});
  add_wall(s, {-2.0, 1.5}, {-2.0, -1.5});
  HybridAStarConfig config;
  HybridAStar unlimited(config);
  REQUIRE(unlimited.plan(s, {}).status == PlanStatus::NoPath);
  const std::size_t exhausted = unlimited.last_stats().expansions;
  REQUIRE(exhausted > 4);
  config.max_expansions = static_cast<int>(exhausted / 2);
  HybridAStar capped(config);
  const PlanResult r = capped.plan(s, {});
  CHECK(r.status == PlanStatus::NoPath);
  CHECK_THAT(r.message, Catch::Matchers::Contains("expansion budget"));
  CHECK(capped.last_stats().expansions == exhausted / 2);
  // A budget of one expansion still finds the direct shot in open space.
  config.max_expansions = 1;
  HybridAStar one(config);
  CHECK(one.plan(open_space({10.0, 0.0, 0.0}), {}).status == PlanStatus::Success);
  config.max_expansions = -1;
  CHECK_THROWS_WITH(HybridAStar(config), Catch::Matchers::Contains("max_expansions"));
}

TEST_CASE("Hybrid A* reports NoPath when the car is walled in", "[hybrid_astar]") {
  Scenario s = open_space({15.0, 0.0, 0.0});
  add_wall(s, {-2.0, -1.5}, {5.0, -1.5});
  add_wall(s, {5.0, -1.5}, {5.0, 1.5});
  add_wall(s, {5.0, 1.5}, {-2.0, 1.5});
  add_wall(s, {-2.0, 1.5}, {-2.0, -1.5});
  HybridAStar planner;
  const PlanResult r = planner.plan(s, {});
  INFO(r.message);
  CHECK(r.status == PlanStatus::NoPath);
  CHECK(r.path.empty());
  CHECK(planner.last_stats().expansions >= 1);
}

TEST_CASE("Hybrid A* failure statuses", "[hybrid_astar]") {
  HybridAStar planner;
  SECTION("start in collision") {
    Scenario s = open_space({10.0, 0.0, 0.0});
    add_wall(s, {1.0, -0.5}, {1.0, 0.5});
    CHECK(planner.plan(s, {}).status == PlanStatus::StartInCollision);
  }
  SECTION("tiny time budget") {
    Scenario s = open_space({16.0, 0.0, 0.0});
    add_wall(s, {8.0, -2.0}, {8.0, 2.0});
    PlanOptions options;
    options.time_budget_s = 1e-9;
    const PlanResult r = planner.plan(s, options);
    CHECK(r.status == PlanStatus::Timeout);
    CHECK_THAT(r.message, Catch::Contains("time budget"));
  }
  SECTION("a huge box: the heuristic's Dijkstra keeps the time budget") {
    // fuzz_planners found it: a goal 1 km from the start gives a box of millions of cells, whose
    // Dijkstra took 24 s under ASan while the budget was 0.3 s.
    Scenario s = open_space({700.0, 700.0, 0.0});
    add_wall(s, {5.0, -2.0}, {5.0, 2.0});
    PlanOptions options;
    options.time_budget_s = 0.02;
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult r = planner.plan(s, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(r.status == PlanStatus::Timeout);
    CHECK_THAT(r.message, Catch::Contains("holonomic heuristic"));
    CHECK(seconds < 2.0);  // the box alone takes ~0.1 s to allocate; the full Dijkstra seconds
  }
  SECTION("HolonomicHeuristic stops at its deadline and says so") {
    GridBox box;
    box.min_x = box.min_y = -1000;
    box.max_x = box.max_y = 1000;
    const HolonomicHeuristic cut(box, {}, {0.0, 0.0}, 0.5, false, std::chrono::steady_clock::now());
    CHECK(cut.timed_out());
    CHECK(cut.reachable_cells() < 4096);
    box.min_x = box.min_y = -20;
    box.max_x = box.max_y = 20;
    const HolonomicHeuristic full(box, {}, {0.0, 0.0}, 0.5);
    CHECK_FALSE(full.timed_out());
    CHECK(full.reachable_cells() == 41 * 41);
  }
  SECTION("non-finite input") {
    Scenario s = open_space({NAN, 0.0, 0.0});
    CHECK(planner.plan(s, {}).status == PlanStatus::InvalidInput);
    s = open_space({10.0, 0.0, 0.0});
    s.obstacle_points.push_back({INFINITY, 0.0});
    CHECK(planner.plan(s, {}).status == PlanStatus::InvalidInput);
    PlanOptions options;
    options.time_budget_s = -1.0;
    CHECK(planner.plan(open_space({10.0, 0.0, 0.0}), options).status == PlanStatus::InvalidInput);
  }
  SECTION("to_string") {
    CHECK(std::string(to_string(PlanStatus::StartInCollision)) == "start_in_collision");
    CHECK(std::string(to_string(PlanStatus::Timeout)) == "timeout");
  }
}

TEST_CASE("Hybrid A* ignores obstacles beyond the radius", "[hybrid_astar]") {
  Scenario s = open_space({10.0, 0.0, 0.0});
  add_wall(s, {30.0, -5.0}, {30.0, 5.0});    // beyond 25 m: dropped
  add_wall(s, {20.0, -40.0}, {20.0, 40.0});  // crosses the disc: clipped
  const Scenario f = filter_obstacles(s, {0.0, 0.0}, 25.0);
  REQUIRE(f.obstacles.size() == 1);
  REQUIRE(f.obstacles[0].nodes.size() == 2);
  CHECK(f.obstacles[0].nodes[0].y == Approx(-15.0));
  CHECK(f.obstacles[0].nodes[1].y == Approx(15.0));
  for (const Point2& p : f.obstacle_points) CHECK(std::hypot(p.x, p.y) <= 25.0);
  CHECK(f.obstacle_points.size() < s.obstacle_points.size());
}

TEST_CASE("Holonomic heuristic matches hand-computed Dijkstra values",
          "[hybrid_astar][heuristic]") {
  GridBox box;
  box.resolution_m = 1.0;
  box.min_x = box.min_y = 0;
  box.max_x = box.max_y = 4;
  const double r2 = std::sqrt(2.0);
  SECTION("free grid: octile distance") {
    const HolonomicHeuristic h(box, {}, {0.0, 0.0}, 0.5);
    CHECK(h.cost(0, 0) == 0.0);
    CHECK(h.cost(4, 0) == Approx(4.0));
    CHECK(h.cost(4, 4) == Approx(4.0 * r2));
    CHECK(h.cost(4, 2) == Approx(2.0 + 2.0 * r2));
    CHECK(h.reachable_cells() == 25);
    CHECK(h.cost(5, 0) == HolonomicHeuristic::kUnreachable);
  }
  SECTION("one blocked cell on the diagonal") {
    const HolonomicHeuristic h(box, {{2.4, 2.0}}, {0.0, 0.0}, 0.5);
    CHECK(h.blocked(2, 2));
    CHECK_FALSE(h.blocked(3, 2));
    CHECK(h.cost(2, 2) == HolonomicHeuristic::kUnreachable);
    CHECK(h.cost(4, 4) == Approx(2.0 + 3.0 * r2));
    CHECK(h.reachable_cells() == 24);
  }
  SECTION("the goal cell is never blocked, its blocked neighbours are") {
    const HolonomicHeuristic h(box, {{0.0, 0.0}}, {0.0, 0.0}, 1.0);
    CHECK(h.cost(0, 0) == 0.0);
    CHECK(h.cost(1, 0) == HolonomicHeuristic::kUnreachable);
    CHECK(h.cost(1, 1) == Approx(r2));
  }
  SECTION("blocked cells next to free ones get a value when asked") {
    // Obstacle at (2, 2), radius 1.0: blocks (2, 2) and its four straight neighbours.
    const HolonomicHeuristic plain(box, {{2.0, 2.0}}, {0.0, 0.0}, 1.0);
    const HolonomicHeuristic valued(box, {{2.0, 2.0}}, {0.0, 0.0}, 1.0, true);
    CHECK(plain.cost(2, 1) == HolonomicHeuristic::kUnreachable);
    CHECK(valued.blocked(2, 1));
    CHECK(valued.cost(2, 1) == Approx(1.0 + r2));  // one diagonal step from free (1, 0)
    CHECK(valued.cost(2, 2) == Approx(2.0 * r2));  // diagonal from free (1, 1)
    CHECK(plain.reachable_cells() == valued.reachable_cells());  // never expanded from
    CHECK(valued.cost(4, 4) == plain.cost(4, 4));                // free cells unchanged
  }
  SECTION("world points map to cells by rounding") {
    const HolonomicHeuristic h(box, {}, {0.2, -0.3}, 0.5);
    CHECK(h.cost_at({3.6, 0.4}) == Approx(4.0));
  }
}

TEST_CASE("Hybrid A* cost terms as in hybrid_a_star.py", "[hybrid_astar]") {
  const HybridAStarConfig c = HybridAStarConfig::preset("paper");
  const double max = c.vehicle.max_steer_rad;
  const auto steers = detail::steering_values(c);
  REQUIRE(steers.size() == 21);
  CHECK(steers.front() == Approx(-max));
  CHECK(steers[19] == Approx(max));
  CHECK(steers.back() == 0.0);

  rs::Path p;
  p.segments[0] = {rs::SegmentType::Left, 2.0};
  p.segments[1] = {rs::SegmentType::Straight, 3.0};
  p.segments[2] = {rs::SegmentType::Right, -1.0};
  p.count = 3;
  // 2 + 3 forward, 1 * BACK_COST reverse, one cusp, two curves, steer changes max + max.
  CHECK(detail::rs_path_cost(p, c) == Approx(5.0 + 5.0 + 100.0 + 2.0 * max + 5.0 * 2.0 * max));
  const HybridAStarConfig n = HybridAStarConfig::preset("paper_new");
  CHECK(detail::rs_path_cost(p, n) == Approx(5.0 + 1.3 + 2.0 + 0.2 * 2.0 * max + 0.1 * 2.0 * max));
}

TEST_CASE("HybridAStarConfig validation and presets", "[hybrid_astar][config]") {
  HybridAStarConfig c;
  CHECK_NOTHROW(c.validate());
  CHECK(c.heuristic_robot_radius() == Approx(0.8));
  CHECK(HybridAStarConfig::preset("paper").heuristic_robot_radius() ==
        Approx(std::hypot(4.95 / 2.0, 1.0)));
  c.xy_resolution_m = -1.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("xy_resolution_m = -1"));
  c = {};
  c.path_step_m = 0.5;
  REQUIRE_THROWS_WITH(HybridAStar{c}, Catch::Contains("path_step_m"));
  c = {};
  c.n_steer = 0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("n_steer = 0"));
  const HybridAStarConfig n = HybridAStarConfig::preset("paper_new");
  CHECK(n.switch_back_cost == 2.0);
  CHECK(n.back_cost == 1.3);
  CHECK(n.heuristic_cost == 1.0);
  CHECK(n.xy_resolution_m == 0.5);
  CHECK(n.n_steer == 20);
  CHECK(n.heuristic == HybridHeuristic::Holonomic);
  CHECK_FALSE(n.search_from_goal);
  // "paper" is the port as the paper ran it: PythonRobotics' weights, heuristic and schedule.
  const HybridAStarConfig paper = HybridAStarConfig::preset("paper");
  CHECK(paper.switch_back_cost == 100.0);
  CHECK(paper.back_cost == 5.0);
  CHECK(paper.steer_change_cost == 5.0);
  CHECK(paper.steer_cost == 1.0);
  CHECK(paper.heuristic_cost == 5.0);
  CHECK(paper.n_steer == 20);
  CHECK(paper.obstacle_radius_m == 25.0);
  CHECK(paper.heuristic_robot_radius_m < 0.0);
  CHECK(paper.grid_margin_cells == 0);
  CHECK(paper.shot_spacing_m == 0.0);
  CHECK_FALSE(paper.back_cost_on_motions);
  CHECK_FALSE(paper.search_from_goal);
  CHECK(paper.heuristic == HybridHeuristic::Holonomic);
  CHECK(HybridAStarConfig::preset("default").heuristic == HybridHeuristic::ReedsSheppGrid);
  c = {};
  c.shot_spacing_m = -1.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("shot_spacing_m = -1"));
  c = {};
  c.max_shot_candidates = -2;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("max_shot_candidates = -2"));
  CHECK(hybrid_heuristic_from_string("holonomic") == HybridHeuristic::Holonomic);
  REQUIRE_THROWS_WITH(hybrid_heuristic_from_string("euclid"), Catch::Contains("'euclid'"));
  REQUIRE_THROWS_WITH(HybridAStarConfig::preset("fast"), Catch::Contains("unknown preset 'fast'"));
}

TEST_CASE("Hybrid A* on a real ParkBench scenario", "[hybrid_astar][parkbench]") {
  const auto files = test::dataset_files(test::Dataset::ParkBench);
  if (files.empty()) return;
  const Scenario s = load_scenario(files.front());
  HybridAStar planner;
  PlanOptions options;
  options.time_budget_s = 2.0;
  const PlanResult r = planner.plan(s, options);
  INFO(s.name << ": " << to_string(r.status) << " " << r.message);
  CHECK(r.status != PlanStatus::InvalidInput);
  CHECK(r.status != PlanStatus::StartInCollision);
  if (r.status == PlanStatus::Success) {
    const CollisionChecker all(s, VehicleParams{});
    for (const PathPoint& p : r.path) CHECK_FALSE(all.collides(p.pose));
  }
  CHECK(r.time_s < 2.5);
}

TEST_CASE("Hybrid A* checks its path against obstacles beyond obstacle_radius_m",
          "[hybrid_astar]") {
  // TPCAP case 19: the goal lies farther from the start than the obstacle radius, so the
  // search does not see the obstacles around the goal. The straight shot below crosses a wall it
  // cannot see; it must be rejected, and any success must be free of every obstacle.
  Scenario s = open_space({40.0, 0.0, 0.0});
  add_wall(s, {30.0, -1.5}, {30.0, 1.5});  // 30 m from the start: filtered out at 25 m
  for (const std::string preset : {"paper", "default"}) {
    HybridAStarConfig config = HybridAStarConfig::preset(preset);
    config.obstacle_radius_m = 25.0;
    config.grid_margin_cells = 12;
    HybridAStar planner(config);
    PlanOptions options;
    options.time_budget_s = 2.0;
    const PlanResult r = planner.plan(s, options);
    INFO(preset << ": " << to_string(r.status) << " " << r.message);
    CHECK(planner.last_stats().rejected_final >= 1);
    if (r.status == PlanStatus::Success) check_path(s, r);
  }
}

TEST_CASE("Hybrid A* searching from the goal or the start", "[hybrid_astar]") {
  // A slot 2.6 m wide between two walls, the target backed in: both directions find a valid path.
  Scenario s = open_space({8.0, -6.0, kPi / 2.0});
  s.start = {0.0, 0.0, 0.0};
  add_wall(s, {6.7, -9.5}, {6.7, -3.5});
  add_wall(s, {9.3, -9.5}, {9.3, -3.5});
  add_wall(s, {6.7, -9.5}, {9.3, -9.5});
  for (const bool from_goal : {true, false}) {
    HybridAStarConfig config;
    config.search_from_goal = from_goal;
    HybridAStar planner(config);
    const PlanResult r = planner.plan(s, {});
    INFO("from_goal " << from_goal << ": " << r.message);
    check_path(s, r);
  }
}

TEST_CASE("Hybrid A* falls back to the start side when the target leaves no room",
          "[hybrid_astar]") {
  // The target footprint is walled in 0.1 m all round: no motion leaves it, so the search from
  // the goal ends at once and the start side is searched (and fails too: it is truly closed).
  Scenario s = open_space({10.0, 0.0, 0.0});
  const double x0 = 10.0 - 1.025 - 0.1, x1 = 10.0 + 3.925 + 0.1, y = 1.1;
  add_wall(s, {x0, -y}, {x1, -y});
  add_wall(s, {x1, -y}, {x1, y});
  add_wall(s, {x1, y}, {x0, y});
  add_wall(s, {x0, y}, {x0, -y});
  HybridAStar planner;
  const PlanResult r = planner.plan(s, {});
  INFO(r.message);
  CHECK(r.status == PlanStatus::NoPath);
  CHECK_THAT(r.message, Catch::Contains("from the goal: open list exhausted after 1 expansions") &&
                            Catch::Contains("from the start: open list exhausted"));
}
