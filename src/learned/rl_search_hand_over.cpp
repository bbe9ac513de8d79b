// RlSearch's hand-over to Hybrid A*, where the policy's tree holds no path.
#include <chrono>
#include <string>

#include "parkbench/learned/rl_search.hpp"
#include "parkbench/planners/hybrid_astar.hpp"

namespace parkbench {

// Hybrid A* in the time left. With a clearance it keeps the clearance first, in half the time
// left; where it finds no such path it plans without it, so that a start Hybrid A* parks within
// half the budget is parked.
PlanResult RlSearch::hand_over(const Scenario& scenario, const PlanOptions& options,
                               const std::string& why, std::chrono::steady_clock::time_point t0) {
  using Clock = std::chrono::steady_clock;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  PlanResult r;
  std::string message = why + ", then Hybrid A*";
  for (const double clearance : {config_.clearance_m, 0.0}) {
    if (clearance == 0.0 && config_.clearance_m > 0.0) {
      if (r.status == PlanStatus::Success || elapsed() >= options.time_budget_s) break;
      message += "; without the clearance, Hybrid A*";
    }
    HybridAStarConfig c = config_.search_fallback;
    c.collision.safety_margin_m += clearance;
    HybridAStar fallback(c);
    PlanOptions rest = options;
    rest.time_budget_s = options.time_budget_s - elapsed();
    // The search that keeps the clearance may find none and run out of time: it gets half.
    if (clearance > 0.0) rest.time_budget_s *= 0.5;
    r = fallback.plan(scenario, rest);
    stats_.fallback_expansions += fallback.last_stats().expansions;
    message += r.status == PlanStatus::Success
                   ? ", " + std::to_string(fallback.last_stats().expansions) + " expansions"
                   : ": " + r.message;
    if (config_.clearance_m == 0.0) break;
  }
  stats_.by_fallback = r.status == PlanStatus::Success;
  r.time_s = elapsed();
  r.message = message;
  return r;
}

}  // namespace parkbench
