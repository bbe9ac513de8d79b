#pragma once
// The generator's solvability check: a scene is kept only when an expert planner parks it
// within a fixed expansion budget (a count, so the verdict is the same on every machine and
// under any load), judged by the evaluator's own success test (eval/metrics.hpp).
#include <cstddef>
#include <string>

#include "parkbench/core/plan_result.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/generator/generator_config.hpp"

namespace parkbench::generator {

struct SolvabilityResult {
  bool solved{false};
  std::string planner;               //!< "primitive_astar" or "hybrid_astar" when solved, else ""
  PlanResult plan;                   //!< the solving plan (or Hybrid A*'s failure when none solved)
  std::size_t hybrid_expansions{0};  //!< Hybrid A*'s expansions (0 when not run)
  bool primitive_run{false};         //!< the primitive expert was tried
  double time_s{0.0};                //!< wall time of the whole check [s] (reported, never decides)
};

//! Tries Hybrid A* (the named preset, LevelConfig::check_hybrid_preset), then the primitive
//! expert, each within its budget of config.check (a budget of 0 skips that planner).
//! Deterministic; never throws on a bad scene (an unknown preset throws parkbench::Error).
SolvabilityResult check_solvable(const Scenario& scene, const GeneratorConfig& config,
                                 const std::string& hybrid_preset);

}  // namespace parkbench::generator
