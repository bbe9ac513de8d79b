#pragma once
// The interface every planner implements (Hybrid A*, the RL planner, ...), and its in/out types.
#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "parkbench/scenario.hpp"

namespace parkbench {

enum class PlanStatus { Success, NoPath, Timeout, StartInCollision, InvalidInput };
const char* to_string(PlanStatus status);

//! One sample of a planned path: rear-axle pose, steering and driving direction.
struct PathPoint {
  Pose pose {};
  double steer_rad {0.0};  //!< [rad]
  int direction {1};       //!< +1 forward, -1 reverse (of the motion that reached this point)
};

struct PlanOptions {
  double time_budget_s {10.0};  //!< wall-clock budget; the planner returns Timeout past it [s]
  //! Seed of randomised planners (OMPL's); each combines it with the scenario's name, so a case
  //! plans the same whichever thread or order runs it. parkbench_eval's --seed.
  std::uint64_t seed {1};
};

//! What every planner returns. `path` is sampled at most 0.1 m apart and starts at the start pose.
struct PlanResult {
  PlanStatus status {PlanStatus::NoPath};
  std::vector<PathPoint> path;
  double time_s {0.0};    //!< planning wall time [s]
  std::string message;    //!< human-readable detail (why it failed)
};

//! A failed plan: `status`, why, and the time since `t0`, when planning began.
inline PlanResult plan_failure(PlanStatus status, std::string message,
                               std::chrono::steady_clock::time_point t0) {
  PlanResult result;
  result.status = status;
  result.message = std::move(message);
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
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
