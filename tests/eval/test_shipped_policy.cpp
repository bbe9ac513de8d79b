// The shipped policies, with the success, distance and pivot figures docs/results.md reports
// as floors and ceilings a regression breaks (planning time is measured by
// benchmarks/bench_rl_planner.cpp, not here): the ParkBench-trained policy of the paper's table
// on its 51 training scenes, the default policy, trained on generated scenes only, and the one
// trained 3 cm clear of every obstacle.
#include <catch2/catch.hpp>
#include <filesystem>
#include <memory>
#include <string>

#include "parkbench/core/collision.hpp"
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {
std::string shipped_policy(const char* model) {
  return (test::repo_dir() / "models" / model / "policy.pbck").string();
}

score::Summary run(const std::vector<Scenario>& scenes, const std::string& preset,
                   const char* model = "ppo_cl_chunk_demo") {
  RlPlannerConfig config = RlPlannerConfig::preset(preset);
  config.policy = shipped_policy(model);
  eval::EvalOptions options;
  options.threads = 2;
  return eval::evaluate(
             scenes, [&] { return std::make_unique<RlPlanner>(config); }, options)
      .summary;
}
}  // namespace

TEST_CASE("The ParkBench-trained policy meets the targets on its training scenes",
          "[evaluation][shipped]") {
  const auto files = test::dataset_files(test::Dataset::ParkBench);
  if (files.empty()) return;
  REQUIRE(files.size() == 51);
  std::vector<Scenario> scenes;
  for (const auto& f : files) scenes.push_back(load_scenario(f));

  const score::Summary greedy = run(scenes, "greedy");
  CHECK(greedy.successes >= 40);
  const score::Summary shot = run(scenes, "shielded_shot");
  CHECK(shot.successes >= 48);
  CHECK(shot.mean_pivots <= 4.3);
  CHECK(shot.mean_distance_m <= 19.2);
  // The targets: at least 47 of 51, at most 19.2 m and 4.3 pivots on average.
  const score::Summary retry = run(scenes, "retry");
  CHECK(retry.successes >= 50);
  CHECK(retry.mean_pivots <= 4.3);
  CHECK(retry.mean_distance_m <= 19.2);
}

TEST_CASE("The default policy parks in scenes it never trained on", "[evaluation][shipped]") {
  // Trained on generated scenes of the training seed range only (models/generalist/README.md):
  // masked greedy it parks all 5 bundled scenes, one of slack for other compilers.
  const std::vector<Scenario> bundled = load_scenario_dir(test::bundled_dir());
  REQUIRE(bundled.size() == 5);
  CHECK(run(bundled, "greedy", "generalist").successes >= 4);
  CHECK(run(bundled, "retry", "generalist").successes == 5);
}

TEST_CASE("The default policy parks in ParkBench scenes it never trained on",
          "[evaluation][shipped]") {
  const auto files = test::dataset_files(test::Dataset::ParkBench);
  if (files.empty()) return;
  std::vector<Scenario> scenes;
  for (const auto& f : files) scenes.push_back(load_scenario(f));
  // models/generalist/README.md: 31 masked greedy, 44 with retry at 19.2 m; one case of slack
  // for other compilers.
  CHECK(run(scenes, "greedy", "generalist").successes >= 30);
  const score::Summary retry = run(scenes, "retry", "generalist");
  CHECK(retry.successes >= 43);
  CHECK(retry.mean_distance_m <= 20.0);
}

TEST_CASE("The clearance policy plans 3 cm clear of every obstacle, by its own env",
          "[evaluation][shipped]") {
  // models/clearance/README.md: masked greedy it parks 4 of the 5 bundled scenes (one of slack
  // for other compilers), and its plans keep the 3 cm it trained with.
  const std::vector<Scenario> bundled = load_scenario_dir(test::bundled_dir());
  REQUIRE(bundled.size() == 5);
  CHECK(run(bundled, "greedy", "clearance").successes >= 3);
  RlPlannerConfig config;
  config.policy = shipped_policy("clearance");
  RlPlanner planner(config);
  REQUIRE(planner.env_config().collision.safety_margin_m == Approx(0.03));
  CollisionConfig three_cm;
  three_cm.safety_margin_m = 0.03;
  int planned = 0;
  for (const Scenario& s : bundled) {
    const PlanResult r = planner.plan(s, {});
    if (r.status != PlanStatus::Success) continue;
    ++planned;
    const CollisionChecker clear(s, planner.env_config().vehicle, three_cm);
    for (const PathPoint& p : r.path) CHECK_FALSE(clear.collides(p.pose));
  }
  CHECK(planned >= 3);
}
