#pragma once
// A safety shield for a chunked policy (not in the paper): before a decision is executed its
// chunk is simulated with the env's own rules (ParkingEnv::simulate); a chunk that would end in
// a collision or out of bounds is swapped for the best-scoring chunk that does not.
#include <vector>

#include "parkbench/env/action_chunking.hpp"
#include "parkbench/env/action_mask.hpp"
#include "parkbench/env/parking_env.hpp"

namespace parkbench {

struct ShieldConfig {
  double pivot_penalty{0.0};  //!< score cost of a direction change inside a chunk (>= 0)
  int max_nodes{4096};        //!< search nodes per intervention; past it the chunk is kept
  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("pivot_penalty", self.pivot_penalty);
    v.field("max_nodes", self.max_nodes);
  }
};

//! A chunk that does not crash, with where it leaves the car.
struct SafeChunk {
  std::vector<int> actions;  //!< the policy's heads (ChunkMode)
  double score{0.0};         //!< sum of the heads' log-softmax - pivot_penalty * direction changes
  LookaheadState end;        //!< the state after it
  Outcome outcome{Outcome::Running};  //!< the outcome of its last executed step
  int direction_changes{0};           //!< forward <-> reverse changes inside it
  //! It reaches the goal or the step limit (its later heads are not executed).
  bool ends_episode() const { return outcome != Outcome::Running; }
};

//! Simulates `actions` (`heads` integers, ChunkMode `chunking.mode`) from `from`; returns the
//! outcome of the step that ended the episode, Running when none did; `end` gets the state.
Outcome simulate_chunk(const ParkingEnv& env, const ActionChunkingConfig& chunking,
                       const LookaheadState& from, const int* actions, int heads,
                       LookaheadState& end);

//! The up to `count` best-scoring safe chunks from `env`'s state, best first, into `out`, for a
//! policy with `heads` x `choices` logits. Exact: best-first search over the chunk's steps with
//! crashing prefixes pruned (scores only fall with depth), at most config.max_nodes nodes. A chunk
//! that reaches the goal or the step limit early is complete; its unexecuted heads are taken from
//! `fill`. Ties: the first in choice order. What the shield prevents is what action mask `mask`
//! forbids (env/action_mask.hpp; Exact: a crash).
void safe_chunks(const ParkingEnv& env, const ActionChunkingConfig& chunking, const float* logits,
                 int heads, int choices, const ShieldConfig& config, int count, const int* fill,
                 std::vector<SafeChunk>& out, ActionMaskKind mask = ActionMaskKind::Exact);
//! The same from state `from` instead of the env's own (a search's node).
void safe_chunks(const ParkingEnv& env, const LookaheadState& from,
                 const ActionChunkingConfig& chunking, const float* logits, int heads, int choices,
                 const ShieldConfig& config, int count, const int* fill,
                 std::vector<SafeChunk>& out, ActionMaskKind mask = ActionMaskKind::Exact);
//! Whether every executed step of chunk `actions` from `from` is allowed by `mask` (it may end the
//! episode early: the rest is not executed).
bool chunk_allowed(const ParkingEnv& env, const ActionChunkingConfig& chunking,
                   const LookaheadState& from, const int* actions, int heads, ActionMaskKind mask);

//! The one-decision shield. `actions` holds the policy's greedy choice. When executing it would
//! crash, writes the best safe chunk (safe_chunks) into `actions` and returns true; returns
//! false, `actions` unchanged, when the greedy chunk is safe or no safe chunk was found.
bool shield_chunk(const ParkingEnv& env, const ActionChunkingConfig& chunking, const float* logits,
                  int heads, int choices, const ShieldConfig& config, int* actions);

}  // namespace parkbench
