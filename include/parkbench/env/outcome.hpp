#pragma once
// How an episode stands after a step: still running, or which terminal event ended it.

namespace parkbench {

enum class Outcome { Running, Goal, Collision, OutOfBounds, Truncated };
const char* to_string(Outcome outcome);

}  // namespace parkbench
