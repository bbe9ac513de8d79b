#pragma once
// Action masks (not in the paper; as HOPE's parking planner and sb3-contrib's MaskablePPO): before
// each decision the env tells which primitives are allowed, so that a policy never takes one that
// crashes. A primitive is masked when ParkingEnv::simulate (step()'s own dynamics, collision
// checker and bounds) ends it in a collision or out of bounds. With action chunking, head k is
// masked in the state that heads 1..k-1 reach (Environment::choose_masked_action). A state in which
// every primitive is masked ends the episode as Outcome::Stuck.
#include <cstdint>
#include <type_traits>
#include <utility>

#include "parkbench/core/actions.hpp"
#include "parkbench/core/field_table.hpp"
#include "parkbench/env/lookahead.hpp"

namespace parkbench {

class ParkingEnv;

enum class ActionMaskKind {
  Off,    //!< every primitive allowed (the paper's env)
  Exact,  //!< masked: a primitive that collides or leaves the bounds
  //! Also masked: a primitive whose successor is a dead end (a running state where Exact masks
  //! every primitive). One step of look-ahead, up to 9 times the cost of Exact.
  Lookahead,
};
inline constexpr config::Choice<ActionMaskKind> kActionMaskNames[] = {
    {"off", ActionMaskKind::Off},
    {"exact", ActionMaskKind::Exact},
    {"lookahead", ActionMaskKind::Lookahead}};
const char* to_string(ActionMaskKind kind);

//! Bit j set: primitive j is allowed.
using PrimitiveMask = std::uint32_t;
static_assert(kNumPrimitives <= 32, "PrimitiveMask holds one bit per primitive");
inline constexpr PrimitiveMask kAllPrimitives = (PrimitiveMask{1} << kNumPrimitives) - 1;
inline bool allows(PrimitiveMask mask, int primitive) { return ((mask >> primitive) & 1u) != 0; }
//! Allowed primitives in `mask`.
inline int count_allowed(PrimitiveMask mask) {
  int n = 0;
  for (; mask != 0; mask &= mask - 1) ++n;
  return n;
}

//! What a mask forbids: a step that ends in a collision or out of bounds.
inline bool is_crash(Outcome outcome) {
  return outcome == Outcome::Collision || outcome == Outcome::OutOfBounds;
}

//! The primitives allowed from `s` in `env`'s current scenario under `kind` (Off: all). After the
//! env's episode ended none is (simulate() replays the end). Allocation-free, never throws.
PrimitiveMask allowed_primitives(const ParkingEnv& env, const LookaheadState& s,
                                 ActionMaskKind kind) noexcept;
//! Whether allowed_primitives(env, s, kind) != 0, found with as few simulations as it takes:
//! primitives that stand still come first (from a running state they never crash).
bool has_allowed_primitive(const ParkingEnv& env, const LookaheadState& s,
                           ActionMaskKind kind) noexcept;
//! allowed_primitives' rule for one primitive: simulates it from `s` (which it advances; `step`
//! gets what the step did) and tells whether `kind` allows it.
bool simulate_allowed(const ParkingEnv& env, LookaheadState& s, int primitive, ActionMaskKind kind,
                      LookaheadStep& step) noexcept;

//! A non-owning reference to "choose head `head`'s choice from its mask" (`choices` bytes, 1 =
//! allowed), for Environment::choose_masked_action: a sampler, an arg-max, a user's function.
//! The callable must outlive the reference (pass a lambda straight into the call).
class HeadChooser {
public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, HeadChooser>>>
  HeadChooser(F&& f)  // NOLINT(google-explicit-constructor): binds a lambda at the call site
      : object_(const_cast<void*>(static_cast<const void*>(&f))),
        call_([](void* o, int head, const std::uint8_t* mask) {
          return (*static_cast<std::remove_reference_t<F>*>(o))(head, mask);
        }) {}
  int operator()(int head, const std::uint8_t* mask) const { return call_(object_, head, mask); }

private:
  void* object_;
  int (*call_)(void*, int, const std::uint8_t*);
};

}  // namespace parkbench
