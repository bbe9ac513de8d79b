#pragma once
// What every planner returns (planners/planner.hpp), as the evaluation reads it: status, path,
// time. Kept apart from the Planner interface so that the evaluation and the tools use it
// without any planner.
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "parkbench/core/field_table.hpp"
#include "parkbench/core/path_point.hpp"

namespace parkbench {

enum class PlanStatus { Success, NoPath, Timeout, StartInCollision, InvalidInput };
inline constexpr config::Choice<PlanStatus> kPlanStatusNames[] = {
    {"success", PlanStatus::Success},
    {"no_path", PlanStatus::NoPath},
    {"timeout", PlanStatus::Timeout},
    {"start_in_collision", PlanStatus::StartInCollision},
    {"invalid_input", PlanStatus::InvalidInput}};

inline const char* to_string(PlanStatus status) {
  return config::name_of(status, kPlanStatusNames);
}

//! What every planner returns. `path` is sampled at most 0.1 m apart and starts at the start pose.
struct PlanResult {
  PlanStatus status{PlanStatus::NoPath};
  std::vector<PathPoint> path;
  double time_s{0.0};   //!< planning wall time [s]
  std::string message;  //!< human-readable detail (why it failed)
  //! (x, y) of each node a search expanded, in order, for pictures of the search (parkbench_eval
  //! --svg-dir); empty for a planner that does not report them.
  std::vector<Point2> expanded;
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

}  // namespace parkbench
