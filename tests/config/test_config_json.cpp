// JSON form of the config structs: round trip, defaults, degrees, typo and type errors.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "parkbench/io/json_file.hpp"
#include "parkbench/parkbench.hpp"

using namespace parkbench;
using nlohmann::json;

TEST_CASE("configs survive a JSON round trip", "[config_json]") {
  EnvConfig env;
  env.vehicle.max_steer_rad = deg_to_rad(30.0);
  env.actions.dt_s = 0.2;
  env.actions.primitives[2].dsteer_deg = 6.0;
  env.reward.goal = 5.0;
  env.reward.charge_remaining_time = true;
  env.observation.max_points = 32;
  env.observation.selection = PointSelection::Nearest;
  env.collision.safety_margin_m = 0.1;
  env.goal_heading_tol_rad = deg_to_rad(5.0);
  env.max_episode_steps = 500;
  const json j = env;
  CHECK(j["vehicle"]["max_steer_deg"].get<double>() == Approx(30.0));
  CHECK(j["goal_heading_tol_deg"].get<double>() == Approx(5.0));
  CHECK_FALSE(j["vehicle"].contains("max_steer_rad"));
  const auto back = j.get<EnvConfig>();
  CHECK(back.vehicle.max_steer_rad == Approx(env.vehicle.max_steer_rad));
  CHECK(back.actions.dt_s == 0.2);
  CHECK(back.actions.primitives[2].dsteer_deg == 6.0);
  CHECK(back.reward.goal == 5.0);
  CHECK(back.reward.charge_remaining_time);
  CHECK(back.observation.max_points == 32);
  CHECK(back.observation.selection == PointSelection::Nearest);
  CHECK(j["observation"]["point_selection"] == "nearest");
  CHECK(back.collision.safety_margin_m == 0.1);
  CHECK(back.goal_heading_tol_rad == Approx(deg_to_rad(5.0)));
  CHECK(back.max_episode_steps == 500);
  CHECK(json(back) == j);

  LoaderConfig loader;
  loader.point_spacing_m = 0.05;
  loader.clear_target_footprint = false;
  const auto loader_back = json(loader).get<LoaderConfig>();
  CHECK(loader_back.point_spacing_m == 0.05);
  CHECK_FALSE(loader_back.clear_target_footprint);
}

TEST_CASE("missing keys keep their defaults", "[config_json]") {
  const auto env = json::parse(R"({"vehicle": {"max_steer_deg": 28}, "max_episode_steps": 300})")
                       .get<EnvConfig>();
  CHECK(env.vehicle.max_steer_rad == Approx(deg_to_rad(28.0)));
  CHECK(env.vehicle.wheelbase == VehicleParams{}.wheelbase);
  CHECK(env.max_episode_steps == 300);
  CHECK(env.reward.goal == RewardConfig{}.goal);
  CHECK(json::object().get<VehicleParams>().max_steer_rad == VehicleParams{}.max_steer_rad);
}

TEST_CASE("typos, wrong types and invalid values are errors naming the key",
          "[config_json][errors]") {
  REQUIRE_THROWS_WITH(json::parse(R"({"vehicle": {"max_stear_deg": 28}})").get<EnvConfig>(),
                      Catch::Contains("config key 'vehicle/max_stear_deg'") &&
                          Catch::Contains("unknown key") && Catch::Contains("max_steer_deg"));
  REQUIRE_THROWS_WITH(json::parse(R"({"wheelbase": "3"})").get<VehicleParams>(),
                      Catch::Contains("config key 'wheelbase'") &&
                          Catch::Contains("expected a finite number, got \"3\""));
  REQUIRE_THROWS_WITH(
      json::parse(R"({"observation": {"point_selection": "random"}})").get<EnvConfig>(),
      Catch::Contains("'observation/point_selection'") && Catch::Contains("nearest, sectors"));
  REQUIRE_THROWS_WITH(json::parse(R"({"observation": {"max_points": 6.5}})").get<EnvConfig>(),
                      Catch::Contains("'observation/max_points'") && Catch::Contains("integer"));
  REQUIRE_THROWS_WITH(json::parse(R"({"clear_target_footprint": 1})").get<LoaderConfig>(),
                      Catch::Contains("true or false"));
  REQUIRE_THROWS_WITH(json::parse(R"({"vehicle": 3})").get<EnvConfig>(),
                      Catch::Contains("vehicle") && Catch::Contains("expected a JSON object"));
  REQUIRE_THROWS_WITH(json::parse(R"({"primitives": [1, 2]})").get<ActionSet>(),
                      Catch::Contains("array of 8"));
  REQUIRE_THROWS_WITH(json::parse(R"({"wheelbase": -1})").get<VehicleParams>(),
                      Catch::Contains("VehicleParams.wheelbase = -1"));
  REQUIRE_THROWS_WITH(json::parse(R"({"cell_size_m": 0})").get<CollisionConfig>(),
                      Catch::Contains("CollisionConfig.cell_size_m = 0"));
}

TEST_CASE("configs save atomically and load from files", "[config_json]") {
  const auto file = std::filesystem::temp_directory_path() / "parkbench_test_env_config.json";
  EnvConfig env;
  env.bounds_margin_m = 4.5;
  io::save_config(env, file);
  CHECK(io::load_config<EnvConfig>(file).bounds_margin_m == 4.5);
  {
    std::ofstream out(file);
    out << R"({"reward": {"goal": 2, "gaol": 3}})";
  }
  REQUIRE_THROWS_WITH(io::load_config<EnvConfig>(file),
                      Catch::Contains(file.string() + ": config key 'reward/gaol'"));
  {
    std::ofstream out(file);
    out << R"({"reward": )";
  }
  REQUIRE_THROWS_WITH(io::load_config<EnvConfig>(file), Catch::Contains("malformed JSON"));
  std::filesystem::remove(file);
  REQUIRE_THROWS_WITH(io::load_config<EnvConfig>(file), Catch::Contains("cannot open"));
  CHECK(io::config_to_string(VehicleParams{}).find("\"max_steer_deg\": 32") != std::string::npos);
}

TEST_CASE("RL planner config: round trip, presets, errors", "[config_json]") {
  RlPlannerConfig c;
  c.policy = "p.pbck";
  c.max_steps = 700;
  c.shield.enabled = true;
  c.shield.search.pivot_penalty = 0.5;
  c.shield.lookahead = 3;
  c.shield.candidates = 5;
  c.shield.search.max_nodes = 999;
  c.shield.avoid_revisits = true;
  c.retry.rollouts = 3;
  c.retry.temperature = 0.7;
  c.retry.seed = 9;
  c.retry.max_steps = 321;
  c.retry.selection = RolloutSelection::FirstSuccess;
  c.goal_shot.enabled = true;
  c.goal_shot.shot.radius_m = 7.5;
  c.goal_shot.shot.candidates = 11;
  c.goal_shot.shot.steer_levels = 2;
  c.goal_shot.shot.max_pivots = 2;
  c.goal_shot.margin_m = 0.25;
  c.retry.stop_greedy_loops = true;
  const json j = c;
  const auto back = j.get<RlPlannerConfig>();
  CHECK(back.policy == "p.pbck");
  CHECK(back.max_steps == 700);
  CHECK(back.shield.enabled);
  CHECK(back.shield.search.pivot_penalty == 0.5);
  CHECK(back.shield.lookahead == 3);
  CHECK(back.shield.candidates == 5);
  CHECK(back.shield.search.max_nodes == 999);
  CHECK(back.shield.avoid_revisits);
  CHECK(back.retry.rollouts == 3);
  CHECK(back.retry.temperature == 0.7);
  CHECK(back.retry.seed == 9);
  CHECK(back.retry.max_steps == 321);
  CHECK(back.retry.selection == RolloutSelection::FirstSuccess);
  CHECK(back.goal_shot.enabled);
  CHECK(back.goal_shot.shot.radius_m == 7.5);
  CHECK(back.goal_shot.shot.candidates == 11);
  CHECK(back.goal_shot.shot.steer_levels == 2);
  CHECK(back.goal_shot.shot.max_pivots == 2);
  CHECK(back.goal_shot.margin_m == 0.25);
  CHECK(back.retry.stop_greedy_loops);
  // A preset first, then single keys override it.
  CHECK(j["shield"]["lookahead"] == 3);  // nested sections, one per aid
  CHECK(j["goal_shot"]["radius_m"] == 7.5);
  CHECK(j["retry"]["selection"] == "first_success");
  const auto preset = json::parse(R"({"preset": "shielded", "policy": "q.pbck",
                                      "shield": {"lookahead": 2}})")
                          .get<RlPlannerConfig>();
  CHECK(preset.shield.enabled);
  CHECK(preset.shield.lookahead == 2);
  CHECK(preset.policy == "q.pbck");
  REQUIRE_THROWS_WITH((json{{"preset", "nope"}, {"policy", "q"}}.get<RlPlannerConfig>()),
                      Catch::Contains("unknown preset 'nope'"));
  const auto fails = [](const char* text) {
    try {
      (void)json::parse(text).get<RlPlannerConfig>();
    } catch (const Error& e) {
      return e.message();
    }
    return std::string("no error");
  };
  CHECK(fails(R"({"policy": "q", "shield": {"lookahead": -1}})") ==
        "config key 'shield': RlShieldConfig.lookahead = -1: must be >= 0");
  CHECK(fails(R"({"policy": "q", "retry": {"rollouts": 0}})") ==
        "config key 'retry': RetryConfig.rollouts = 0: must be >= 1");
  CHECK_THAT(fails(R"({"policy": "q", "goal_shot": {"enabled": true, "radius_m": 0}})"),
             Catch::StartsWith("config key 'goal_shot': GoalShotConfig.radius_m = 0"));
  CHECK_THAT(fails(R"({"policy": "q", "shield_lookahead": 1})"),  // the flat keys of before
             Catch::StartsWith("config key 'shield_lookahead': unknown key"));
  REQUIRE_THROWS_WITH((json{{"policy", "q"}, {"sheild", true}}.get<RlPlannerConfig>()),
                      Catch::Contains("sheild"));
}
