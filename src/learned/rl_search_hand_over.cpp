// RlSearch's hand-over to Hybrid A*, where the policy's tree holds no path.
#include <chrono>
#include <string>

#include "parkbench/learned/rl_search.hpp"
#include "parkbench/planners/hybrid_astar.hpp"

namespace parkbench {

// Hybrid A* in the time left. The clearance is its headroom: kept where Hybrid A* finds such a
// path in half the time left, and otherwise left out, so that a start Hybrid A* parks within
// half the budget is parked.
PlanResult RlSearch::hand_over(const Scenario& scenario, const PlanOptions& options,
                               const std::string& why, std::chrono::steady_clock::time_point t0) {
  using Clock = std::chrono::steady_clock;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  HybridAStarConfig c = config_.search_fallback;
  c.headroom.clearance_m += config_.clearance_m;
  HybridAStar fallback(c);
  PlanOptions rest = options;
  rest.time_budget_s = options.time_budget_s - elapsed();
  if (!(rest.time_budget_s > 0.0))  // spent between the caller's check and here
    return plan_failure(PlanStatus::Timeout, why + ", and no time was left for Hybrid A*", t0);
  PlanResult r = fallback.plan(scenario, rest);
  const HybridAStarStats& searched = fallback.last_stats();
  stats_.fallback_expansions += searched.expansions;
  stats_.by_fallback = r.status == PlanStatus::Success;
  r.message =
      why + ", then Hybrid A*" +
      (config_.clearance_m > 0.0 && searched.without_headroom ? " without the clearance" : "") +
      (r.status == PlanStatus::Success ? ", " + std::to_string(searched.expansions) + " expansions"
                                       : ": " + r.message);
  r.time_s = elapsed();
  return r;
}

}  // namespace parkbench
