// 00_quick_start: the README's example. Load a scene, plan it with Hybrid A*, with the shipped
// policy and with the policy-guided search, judge each path as the evaluation does, and draw
// them (SVGs in the temp folder).
//
//   example_00_quick_start [SCENARIO_FILE [POLICY_FILE]]
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "parkbench/parkbench.hpp"

int main(int argc, char** argv) {
  using namespace parkbench;
  try {
    const std::string dir = PARKBENCH_EXAMPLE_SOURCE_DIR;
    const Scenario scene = load_scenario(argc > 1 ? argv[1] : dir + "/scenarios/angled_slot.json");

    HybridAStar astar;  // our default settings (docs/planners.md)
    RlPlannerConfig config = RlPlannerConfig::preset("retry");  // with the test-time aids
    config.policy = argc > 2 ? argv[2] : dir + "/models/generalist/policy.pbck";
    RlPlanner policy(config);
    RlSearchConfig search_config;  // the policy's decisions searched, then Hybrid A*
    search_config.policy = config.policy;
    RlSearch search(search_config);

    const score::SuccessCriteria criteria;  // 0.2 m, 3 degrees, no collision
    const CollisionChecker judge(scene, criteria.vehicle);
    for (Planner* planner : {static_cast<Planner*>(&astar), static_cast<Planner*>(&policy),
                             static_cast<Planner*>(&search)}) {
      const PlanResult plan = planner->plan(scene, PlanOptions{});
      const auto m = score::evaluate_case(scene, plan, plan.time_s, judge, criteria);
      std::printf("%-12s %-8s %6.2f m %2d pivots %8.2f ms\n", planner->name().c_str(),
                  m.success ? "parked" : "failed", m.distance_m, m.pivots, 1e3 * plan.time_s);
      render::SvgOptions picture;
      picture.path = plan.path;
      const auto file = std::filesystem::temp_directory_path() / (planner->name() + "_path.svg");
      render::save_svg(render::scenario_svg(scene, picture), file);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
