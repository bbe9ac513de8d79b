// Huge time budgets: a budget in seconds converted to the clock's nanoseconds overflowed above
// about 9.2e9 s and wrapped into the past, so every planner timed out at once. The deadline is
// now saturating (planners/detail/deadline.hpp).
#include <catch2/catch.hpp>
#include <chrono>
#include <limits>

#include "parkbench/planners/detail/deadline.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/ompl_planner.hpp"

using namespace parkbench;

namespace {

//! Open space, the target 10 m straight ahead: planned in one Reeds-Shepp shot.
Scenario open_road() {
  Scenario s;
  s.name = "open_road";
  s.start = {0.0, 0.0, 0.0};
  s.target = {10.0, 0.0, 0.0};
  s.obstacles.push_back({{{-5.0, 8.0}, {20.0, 8.0}}});
  s.obstacle_points = {{-5.0, 8.0}, {20.0, 8.0}};
  return s;
}

}  // namespace

TEST_CASE("deadline_after saturates instead of overflowing", "[planner][deadline]") {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point now = Clock::now();
  CHECK(detail::deadline_after<Clock>(now, 5.0) - now == std::chrono::seconds(5));
  for (const double huge : {1e10, 9.3e9, 1e18, 1e300, std::numeric_limits<double>::max()}) {
    INFO("budget " << huge << " s");
    CHECK(detail::deadline_after<Clock>(now, huge) > now + std::chrono::hours(24 * 365));
  }
  CHECK(detail::deadline_after<Clock>(now, 1e300) == Clock::time_point::max());
}

TEST_CASE("A time budget of 1e10 s is a long budget, not none", "[planner][deadline]") {
  PlanOptions options;
  for (const double budget : {1e10, 1e300}) {
    options.time_budget_s = budget;
    INFO("budget " << budget << " s");
    HybridAStar hybrid;
    const PlanResult r = hybrid.plan(open_road(), options);
    INFO(to_string(r.status) << ": " << r.message);
    CHECK(r.status == PlanStatus::Success);
    if (ompl_available()) {
      OmplPlannerConfig c;
      c.algorithm = OmplAlgorithm::RrtConnect;  // stops at its first solution
      c.simplify = false;
      const PlanResult o = make_ompl_planner(c)->plan(open_road(), options);
      INFO(to_string(o.status) << ": " << o.message);
      CHECK(o.status == PlanStatus::Success);
    }
  }
}
