#pragma once
// The interface every planner implements (Hybrid A*, the RL planner, ...); its result type is
// core/plan_result.hpp.
#include <cmath>
#include <cstdint>
#include <string>

#include "parkbench/core/plan_result.hpp"
#include "parkbench/core/scenario.hpp"

namespace parkbench {

struct PlanOptions {
  double time_budget_s{10.0};  //!< wall-clock budget; the planner returns Timeout past it [s]
  //! Seed of randomised planners (OMPL's); each combines it with the scenario's name, so a case
  //! plans the same whichever thread or order runs it. parkbench_eval's --seed.
  std::uint64_t seed{1};
};

//! Why `scenario` and `options` cannot be planned, "" when they can: a non-finite start, target
//! or obstacle coordinate, or a time budget that is not a positive number. Every planner answers
//! such input with PlanStatus::InvalidInput and this message, before any work.
inline std::string invalid_plan_input(const Scenario& scenario, const PlanOptions& options) {
  if (!is_finite(scenario.start) || !is_finite(scenario.target) || !obstacles_finite(scenario))
    return "non-finite start, target or obstacle coordinate";
  if (!(std::isfinite(options.time_budget_s) && options.time_budget_s > 0.0))
    return "time_budget_s = " + std::to_string(options.time_budget_s) + " must be > 0";
  return "";
}

class Planner {
public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  //! Plans from scenario.start to scenario.target. Throws only on a misconfigured planner;
  //! bad scenario input returns PlanStatus::InvalidInput.
  virtual PlanResult plan(const Scenario& scenario, const PlanOptions& options) = 0;
};

}  // namespace parkbench
