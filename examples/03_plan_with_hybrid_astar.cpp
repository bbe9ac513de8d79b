// Example 03: plan a parking manoeuvre with the Hybrid A* baseline.
//
// Loads one scenario (a file given on the command line, else the first of the default scenario
// folder: the real ParkBench copy when present, else the bundled scenarios/), runs Hybrid A* with
// the paper's best configuration (appendix E, preset "paper") and prints the outcome and the
// paper's metrics: status, travel distance, pivots (forward <-> reverse changes) and planning time.
#include <filesystem>
#include <iostream>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/score/metrics.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  try {
    fs::path file;
    if (argc > 1) {
      file = argv[1];
    } else {
      const fs::path dir = parkbench::default_scenario_dir(PARKBENCH_EXAMPLE_SCENARIO_DIR);
      for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".json" && (file.empty() || entry.path() < file))
          file = entry.path();
      if (file.empty()) throw parkbench::Error("no scenario files in " + dir.string());
    }
    const parkbench::Scenario scenario = parkbench::load_scenario(file);

    // The paper's best configuration; HybridAStarConfig{} is our faster default (docs/planners.md).
    parkbench::HybridAStar planner(parkbench::HybridAStarConfig::preset("paper"));
    parkbench::PlanOptions options;
    options.time_budget_s = 10.0;
    const parkbench::PlanResult result = planner.plan(scenario, options);

    // Judge the path as the evaluation does: against every obstacle of the scenario.
    const parkbench::score::SuccessCriteria criteria;
    const parkbench::CollisionChecker all(scenario, criteria.vehicle);
    const auto metrics =
        parkbench::score::evaluate_case(scenario, result, result.time_s, all, criteria);

    std::cout << "scenario  " << scenario.name << '\n'
              << "status    " << parkbench::to_string(result.status) << "  (" << result.message
              << ")\n"
              << "success   " << (metrics.success ? "yes" : "no") << '\n'
              << "points    " << result.path.size() << '\n'
              << "length    " << metrics.distance_m << " m\n"
              << "pivots    " << metrics.pivots << '\n'
              << "time      " << result.time_s << " s  (" << planner.last_stats().expansions
              << " expansions)\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
