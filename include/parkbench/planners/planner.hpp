#pragma once
// The interface every planner implements (Hybrid A*, the RL planner, ...); its result type is
// core/plan_result.hpp.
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

class Planner {
public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  //! Plans from scenario.start to scenario.target. Throws only on a misconfigured planner;
  //! bad scenario input returns PlanStatus::InvalidInput.
  virtual PlanResult plan(const Scenario& scenario, const PlanOptions& options) = 0;
};

}  // namespace parkbench
