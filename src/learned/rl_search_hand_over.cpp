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
  std::string message = why + ", then Hybrid A*";
  // Hybrid A* with `clearance` on top of its own margin, in `share` of the time left.
  auto search = [&](double clearance, double share) {
    HybridAStarConfig c = config_.search_fallback;
    c.collision.safety_margin_m += clearance;
    HybridAStar fallback(c);
    PlanOptions rest = options;
    rest.time_budget_s = share * (options.time_budget_s - elapsed());
    PlanResult r = fallback.plan(scenario, rest);
    stats_.fallback_expansions += fallback.last_stats().expansions;
    message += r.status == PlanStatus::Success
                   ? ", " + std::to_string(fallback.last_stats().expansions) + " expansions"
                   : ": " + r.message;
    return r;
  };
  // The search that keeps the clearance may find none and run out of time: it gets half.
  PlanResult r = search(config_.clearance_m, config_.clearance_m > 0.0 ? 0.5 : 1.0);
  if (config_.clearance_m > 0.0 && r.status != PlanStatus::Success &&
      elapsed() < options.time_budget_s) {
    message += "; without the clearance, Hybrid A*";
    r = search(0.0, 1.0);
  }
  stats_.by_fallback = r.status == PlanStatus::Success;
  r.time_s = elapsed();
  r.message = message;
  return r;
}

}  // namespace parkbench
