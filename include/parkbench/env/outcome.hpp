#pragma once
// How an episode stands after a step: still running, or which terminal event ended it.

namespace parkbench {

//! Stuck (with an action mask on, env/action_mask.hpp): the car reached a state from which every
//! primitive is masked, so no allowed action is left; a failure, like a collision.
enum class Outcome { Running, Goal, Collision, OutOfBounds, Truncated, Stuck };
const char* to_string(Outcome outcome);

}  // namespace parkbench
