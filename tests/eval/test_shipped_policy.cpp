// The shipped policy on the 51 ParkBench scenes, from the logged starts: the success, distance
// and pivot figures docs/results.md reports, as floors and ceilings a regression breaks
// (planning time is measured by benchmarks/bench_rl_planner.cpp, not here).
#include <catch2/catch.hpp>
#include <filesystem>
#include <memory>

#include "parkbench/eval/evaluation.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {
eval::Summary run(const std::vector<Scenario>& scenes, const std::string& preset) {
  RlPlannerConfig config = RlPlannerConfig::preset(preset);
  config.policy =
      (test::bundled_dir().parent_path() / "models" / "ppo_cl_chunk_demo" / "policy.pbck").string();
  eval::EvalOptions options;
  options.threads = 2;
  return eval::evaluate(
             scenes, [&] { return std::make_unique<RlPlanner>(config); }, options)
      .summary;
}
}  // namespace

TEST_CASE("The shipped policy meets the targets on ParkBench", "[evaluation][shipped]") {
  const auto files = test::json_files(test::shared_dir());
  if (files.empty()) {
    WARN("ParkBench data not found at " << test::shared_dir() << "; skipped");
    return;
  }
  REQUIRE(files.size() == 51);
  std::vector<Scenario> scenes;
  for (const auto& f : files) scenes.push_back(load_scenario(f));

  const eval::Summary greedy = run(scenes, "greedy");
  CHECK(greedy.successes >= 40);
  const eval::Summary shot = run(scenes, "shielded_shot");
  CHECK(shot.successes >= 48);
  CHECK(shot.mean_pivots <= 4.3);
  CHECK(shot.mean_distance_m <= 19.2);
  // The targets: at least 47 of 51, at most 19.2 m and 4.3 pivots on average.
  const eval::Summary retry = run(scenes, "retry");
  CHECK(retry.successes >= 50);
  CHECK(retry.mean_pivots <= 4.3);
  CHECK(retry.mean_distance_m <= 19.2);
}
