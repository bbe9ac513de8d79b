#pragma once
// What CartPole and Acrobot report beside their observation at a reset and after a step, as
// Gymnasium's environments do under the TimeLimit that gymnasium.make adds.
#include "parkbench/env/step_result.hpp"

namespace parkbench::classic_control {

//! A reset: no reward, nothing ended.
inline void start_episode(StepResult& out) {
  out.reward = 0.0;
  out.terminated = out.truncated = false;
  out.info = StepInfo{};
}

//! Step `steps` of an episode of at most `max_steps`: truncated at the limit even when the step
//! also terminates (TimeLimit), one primitive a step; `ended` is the outcome a termination
//! reports.
inline void finish_step(StepResult& out, bool terminated, double reward, int steps, int max_steps,
                        Outcome ended) {
  out.terminated = terminated;
  out.truncated = steps >= max_steps;
  out.reward = reward;
  out.info = StepInfo{};
  out.info.steps = steps;
  out.info.primitive_steps = 1;
  out.info.outcome = out.terminated ? ended : out.truncated ? Outcome::Truncated : Outcome::Running;
}

}  // namespace parkbench::classic_control
