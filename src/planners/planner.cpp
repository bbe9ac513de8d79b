#include "parkbench/planners/planner.hpp"

namespace parkbench {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::Success: return "success";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::StartInCollision: return "start_in_collision";
    case PlanStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

}  // namespace parkbench
