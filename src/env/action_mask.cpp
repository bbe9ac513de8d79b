// Action masks by the env's own step rules (ParkingEnv::simulate), and the Environment defaults
// for envs without masks.
#include "parkbench/env/action_mask.hpp"

#include <algorithm>

#include "parkbench/env/environment.hpp"
#include "parkbench/env/parking_env.hpp"

namespace parkbench {

const char* to_string(ActionMaskKind kind) { return config::name_of(kind, kActionMaskNames); }

namespace {
//! The primitives in the order has_allowed_primitive tries them: standstill ones first.
struct TryOrder {
  int index[kNumPrimitives];
  explicit TryOrder(const ActionSet& actions) {
    int n = 0;
    for (int pass = 0; pass < 2; ++pass)
      for (int j = 0; j < static_cast<int>(kNumPrimitives); ++j)
        if ((actions.control(static_cast<std::size_t>(j)).ds_m == 0.0) == (pass == 0))
          index[n++] = j;
  }
};

bool exact_allows(const ParkingEnv& env, const LookaheadState& s, int j) noexcept {
  LookaheadState next = s;
  return !is_crash(env.simulate(next, j).outcome);
}

// Exact: the primitives whose step does not crash.
PrimitiveMask exact_mask(const ParkingEnv& env, const LookaheadState& s) noexcept {
  PrimitiveMask mask = 0;
  for (int j = 0; j < static_cast<int>(kNumPrimitives); ++j)
    if (exact_allows(env, s, j)) mask |= PrimitiveMask{1} << j;
  return mask;
}

bool exact_any(const ParkingEnv& env, const LookaheadState& s, const TryOrder& order) noexcept {
  for (const int j : order.index)
    if (exact_allows(env, s, j)) return true;
  return false;
}
}  // namespace

bool simulate_allowed(const ParkingEnv& env, LookaheadState& s, int primitive, ActionMaskKind kind,
                      LookaheadStep& step) noexcept {
  step = env.simulate(s, primitive);
  if (kind == ActionMaskKind::Off) return true;
  if (is_crash(step.outcome)) return false;
  // A successor that ends the episode (goal, step limit) needs no way on.
  if (kind == ActionMaskKind::Lookahead && step.outcome == Outcome::Running)
    return exact_any(env, s, TryOrder(env.config().actions));
  return true;
}

bool has_allowed_primitive(const ParkingEnv& env, const LookaheadState& s,
                           ActionMaskKind kind) noexcept {
  if (kind == ActionMaskKind::Off) return true;
  const TryOrder order(env.config().actions);
  if (kind == ActionMaskKind::Exact) return exact_any(env, s, order);
  LookaheadStep step;
  for (const int j : order.index) {
    LookaheadState next = s;
    if (simulate_allowed(env, next, j, kind, step)) return true;
  }
  return false;
}

PrimitiveMask allowed_primitives(const ParkingEnv& env, const LookaheadState& s,
                                 ActionMaskKind kind) noexcept {
  if (kind == ActionMaskKind::Off) return kAllPrimitives;
  if (kind == ActionMaskKind::Exact) return exact_mask(env, s);
  PrimitiveMask mask = 0;
  LookaheadStep step;
  for (int j = 0; j < static_cast<int>(kNumPrimitives); ++j) {
    LookaheadState next = s;
    if (simulate_allowed(env, next, j, kind, step)) mask |= PrimitiveMask{1} << j;
  }
  return mask;
}

int Environment::action_mask(const int* /*prefix*/, int /*head*/, std::uint8_t* out) const {
  const int choices = action_space().choices;
  std::fill(out, out + choices, std::uint8_t{1});
  return choices;
}

int Environment::choose_masked_action(HeadChooser choose, int fill, int* action,
                                      std::uint8_t* masks) const {
  const ActionSpace space = action_space();
  int chosen = 0;
  for (int head = 0; head < space.heads; ++head) {
    std::uint8_t* mask = masks + static_cast<std::ptrdiff_t>(head) * space.choices;
    if (action_mask(action, head, mask) > 0) {
      action[head] = choose(head, mask);
      ++chosen;
    } else {
      action[head] = fill;
    }
  }
  return chosen;
}

}  // namespace parkbench
