#pragma once
// How an episode stands after a step: still running, or which terminal event ended it.
#include "parkbench/core/field_table.hpp"

namespace parkbench {

//! Stuck (with an action mask on, env/action_mask.hpp): the car reached a state from which every
//! primitive is masked, so no allowed action is left; a failure, like a collision.
enum class Outcome { Running, Goal, Collision, OutOfBounds, Truncated, Stuck };
//! to_string's names; in Outcome's order, as the Python module's OUTCOMES index them.
inline constexpr config::Choice<Outcome> kOutcomeNames[] = {
    {"running", Outcome::Running},     {"goal", Outcome::Goal},
    {"collision", Outcome::Collision}, {"out_of_bounds", Outcome::OutOfBounds},
    {"truncated", Outcome::Truncated}, {"stuck", Outcome::Stuck}};
const char* to_string(Outcome outcome);

}  // namespace parkbench
