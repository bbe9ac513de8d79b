// The solvability check of generated scenes.
#include "parkbench/generator/solvability.hpp"

#include <chrono>

#include "parkbench/core/collision.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/planners/hybrid_astar.hpp"
#include "parkbench/planners/primitive_search.hpp"
#include "parkbench/score/metrics.hpp"

namespace parkbench::generator {

namespace {
// The budgets are expansion counts; the time budget only has to stay out of their way.
constexpr double kUnlimited_s = 1e9;
}  // namespace

SolvabilityResult check_solvable(const Scenario& scene, const GeneratorConfig& config,
                                 const std::string& hybrid_preset) {
  const auto t0 = std::chrono::steady_clock::now();
  SolvabilityResult out;
  score::SuccessCriteria criteria;
  criteria.vehicle = config.vehicle;
  const CollisionChecker all_obstacles(scene, config.vehicle, criteria.collision);
  PlanOptions options;
  options.time_budget_s = kUnlimited_s;
  auto judge = [&](const PlanResult& plan, const char* name) {
    const score::CaseMetrics m =
        score::evaluate_case(scene, plan, plan.time_s, all_obstacles, criteria);
    if (!m.success) return false;
    out.solved = true;
    out.planner = name;
    out.plan = plan;
    return true;
  };
  // Hybrid A* first: on these scenes it is usually the faster of the two by far (its
  // Reeds-Shepp shots finish most parking manoeuvres in a few hundred expansions); the primitive
  // expert catches the scenes where its coarse grid misses a tight slot.
  if (config.check.hybrid_max_expansions > 0) {
    // Pinned per level (LevelConfig::check_hybrid_preset; "paper" unless the level says other):
    // a new Hybrid A* default must not change which scenes a seed of those levels gives.
    HybridAStarConfig hybrid = HybridAStarConfig::preset(hybrid_preset);
    hybrid.vehicle = config.vehicle;
    hybrid.max_expansions = config.check.hybrid_max_expansions;
    HybridAStar planner(hybrid);
    PlanResult plan = planner.plan(scene, options);
    out.hybrid_expansions = planner.last_stats().expansions;
    if (!(plan.status == PlanStatus::Success && judge(plan, "hybrid_astar")))
      out.plan = std::move(plan);
  }
  if (!out.solved && config.check.primitive_max_expansions > 0) {
    PrimitiveSearchConfig search;
    search.max_expansions = config.check.primitive_max_expansions;
    EnvConfig env;
    env.vehicle = config.vehicle;
    PrimitiveAStar expert(search, env);
    const PlanResult plan = expert.plan(scene, options);
    out.primitive_run = true;
    if (plan.status == PlanStatus::Success) judge(plan, "primitive_astar");
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace parkbench::generator
