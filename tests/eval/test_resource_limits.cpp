// Bounded resources: huge scenes and configs are handled within the bounds
// docs/reliability.md states, or rejected with a parkbench::Error naming the limit; never left
// to the kernel's OOM killer. The inputs trip the limits cheaply (no test allocates more than
// ~20 MB): a loader that counts before it interpolates, limits checked before allocation.
#include <catch2/catch.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/limits.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/rl/network_config.hpp"
#include "parkbench/rl/train_config.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {
// Start and target `span_m` apart along x, a wall beside the whole way (every node lies within
// the loader's outlier radius of the start or the target, so none is dropped).
Scenario long_scene(double span_m) {
  Scenario s;
  s.name = "long";
  s.start = {0.0, 0.0, 0.0};
  s.target = {span_m, 0.0, 0.0};
  test::add_wall(s, {-5.0, 6.0}, {span_m + 5.0, 6.0});
  s.obstacle_points.clear();
  return s;
}
}  // namespace

TEST_CASE("A scene spanning 10 km loads and simulates, 10 km x 10 km is refused clearly",
          "[resource_limits]") {
  const Scenario s = parse_scenario(scenario_to_json(long_scene(10'000.0)), "long.json");
  CHECK(s.obstacle_points.size() > 100'000);  // 0.1 m apart over 10 km
  const World world(s, EnvConfig{});
  CHECK(world.bounds().max_x - world.bounds().min_x > 10'000.0);
  CHECK_FALSE(world.checker().collides(s.start));

  Scenario square = long_scene(10.0);
  square.obstacle_points = {{-5'000.0, -5'000.0}, {5'000.0, 5'000.0}};
  REQUIRE_THROWS_WITH(World(square, EnvConfig{}), Catch::Contains("too large for the point grid"));
}

TEST_CASE("A file asking for more obstacle points than the limit fails before allocating them",
          "[resource_limits]") {
  // 10 km at 5 mm: 2 million points asked for by a 2 kB file.
  LoaderConfig fine;
  fine.point_spacing_m = 0.005;
  REQUIRE_THROWS_WITH(
      parse_scenario(scenario_to_json(long_scene(10'000.0)), "fine.json", fine),
      Catch::Contains("fine.json") && Catch::Contains("more than the limit of 1000000"));
}

TEST_CASE("Scenes built in code with too many points are refused by the checker and World",
          "[resource_limits]") {
  Scenario s = long_scene(10.0);
  s.obstacle_points.assign(kMaxObstaclePoints + 1, Point2{3.0, 20.0});  // 16 MB
  CHECK_THROWS_WITH(CollisionChecker(s, VehicleParams{}, CollisionConfig{}),
                    Catch::Contains("at most 1000000"));
  CHECK_THROWS_WITH(World(s, EnvConfig{}), Catch::Contains("more than the limit"));
  // Through a planner the scene is an error too, not a crash (the RL planners build a World).
  for (const PlannerEntry& e : planner_entries()) {
    // test_evaluation.cpp registers a fake that claims Success on any scene; when Catch runs
    // every case in one process it is in the registry here too.
    if (e.description == test::kTestPlannerDescription) continue;
    INFO("planner " << e.name);
    nlohmann::json config = nlohmann::json::object();
    if (e.name == "rl" || e.name == "rl_search")  // the planners driven by a policy
      config["policy"] = (test::generated_scenes_policy()).string();
    std::unique_ptr<Planner> planner = make_planner(e.name, config);
    try {
      const PlanResult r = planner->plan(s, {});
      CHECK(r.status != PlanStatus::Success);
    } catch (const Error& error) {
      CHECK_THAT(error.what(), Catch::Contains("1000000"));
    }
  }
}

TEST_CASE("Configs asking for 10^9 envs, steps or widths are rejected", "[resource_limits]") {
  rl::TrainConfig c;
  c.num_envs = 1'000'000'000;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("num_envs") && Catch::Contains("4096"));
  c = {};
  c.num_threads = 1'000'000'000;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("num_threads"));
  c = {};
  c.ppo.n_steps = 1'000'000'000;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("1048576 transitions"));
  c = {};
  c.env.observation.max_points = 1'000'000'000;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("max_points"));
  rl::NetworkConfig n;
  n.embed_dim = 1 << 30;
  CHECK_THROWS_WITH(n.validate(), Catch::Contains("embed_dim") && Catch::Contains("<= 4096"));
  n = {};
  n.trunk_layers = 1'000'000'000;
  CHECK_THROWS_WITH(n.validate(), Catch::Contains("trunk_layers"));
  n = {};
  n.max_points = 1'000'000'000;
  CHECK_THROWS_WITH(n.validate(), Catch::Contains("max_points"));
}
