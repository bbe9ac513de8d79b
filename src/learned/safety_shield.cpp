#include "parkbench/learned/safety_shield.hpp"

#include <algorithm>
#include <queue>

#include "parkbench/rl/ppo_loss.hpp"

namespace parkbench {

namespace {
// Executes one head's choice from `s`: one primitive in Sequence mode, `horizon` in Repeat mode;
// stops at the first step that ends the episode. `allowed` tells whether `mask` allows every
// step executed (the mask's own rule, simulate_allowed).
LookaheadStep simulate_head(const ParkingEnv& env, const ActionChunkingConfig& chunking, int choice,
                            LookaheadState& s, int& direction_changes, ActionMaskKind mask,
                            bool& allowed) {
  LookaheadStep step;
  allowed = true;
  const int repeats = chunking.mode == ChunkMode::Sequence ? 1 : chunking.horizon;
  for (int k = 0; k < repeats && step.outcome == Outcome::Running; ++k) {
    allowed = simulate_allowed(env, s, choice, mask, step) && allowed;
    direction_changes += step.direction_change ? 1 : 0;
  }
  return step;
}
}  // namespace

Outcome simulate_chunk(const ParkingEnv& env, const ActionChunkingConfig& chunking,
                       const LookaheadState& from, const int* actions, int heads,
                       LookaheadState& end) {
  end = from;
  int ignored = 0;
  bool allowed = true;
  for (int head = 0; head < heads; ++head) {
    const LookaheadStep step =
        simulate_head(env, chunking, actions[head], end, ignored, ActionMaskKind::Off, allowed);
    if (step.outcome != Outcome::Running) return step.outcome;
  }
  return Outcome::Running;
}

bool chunk_allowed(const ParkingEnv& env, const ActionChunkingConfig& chunking,
                   const LookaheadState& from, const int* actions, int heads, ActionMaskKind mask) {
  LookaheadState s = from;
  int ignored = 0;
  bool allowed = true;
  for (int head = 0; head < heads; ++head) {
    const LookaheadStep step =
        simulate_head(env, chunking, actions[head], s, ignored, mask, allowed);
    if (!allowed) return false;
    if (step.outcome != Outcome::Running) return true;
  }
  return true;
}

void safe_chunks(const ParkingEnv& env, const ActionChunkingConfig& chunking, const float* logits,
                 int heads, int choices, const ShieldConfig& config, int count, const int* fill,
                 std::vector<SafeChunk>& out, ActionMaskKind mask) {
  safe_chunks(env, env.lookahead_state(), chunking, logits, heads, choices, config, count, fill,
              out, mask);
}

void safe_chunks(const ParkingEnv& env, const LookaheadState& from,
                 const ActionChunkingConfig& chunking, const float* logits, int heads, int choices,
                 const ShieldConfig& config, int count, const int* fill,
                 std::vector<SafeChunk>& out, ActionMaskKind mask) {
  out.clear();
  // Best first over prefixes, each head simulated only when its prefix is popped (deferred
  // evaluation): a prefix is queued at its parent's score plus the head's log-probability, an
  // upper bound of its true score (the simulation can only subtract a pivot penalty), so the
  // chunks still come out best first, and the choices never popped cost no simulation.
  struct Node {
    double score;
    int depth;  // heads chosen (heads once complete)
    int parent;
    int choice;
    bool simulated;  // `state` is the state after its head
    LookaheadState state;
    Outcome outcome;  // of the head's last step
    int changes;      // direction changes from the chunk's start
  };
  std::vector<Node> nodes{{0.0, 0, -1, -1, true, from, Outcome::Running, 0}};
  std::vector<double> log_norm(static_cast<std::size_t>(heads));
  for (int head = 0; head < heads; ++head)
    log_norm[head] = rl::detail::log_sum_exp(logits + head * choices, choices);
  auto worse = [&](int a, int b) {  // ties: the earlier node first
    return nodes[a].score < nodes[b].score || (nodes[a].score == nodes[b].score && a > b);
  };
  std::priority_queue<int, std::vector<int>, decltype(worse)> open(worse);
  open.push(0);
  while (!open.empty() && static_cast<int>(out.size()) < count) {
    const int index = open.top();
    open.pop();
    if (!nodes[index].simulated) {
      Node& n = nodes[index];
      const Node& parent = nodes[static_cast<std::size_t>(n.parent)];
      n.state = parent.state;
      int changes = 0;
      bool allowed = true;
      const LookaheadStep step =
          simulate_head(env, chunking, n.choice, n.state, changes, mask, allowed);
      if (!allowed) continue;
      n.simulated = true;
      n.outcome = step.outcome;
      n.changes = parent.changes + changes;
      if (n.outcome != Outcome::Running) n.depth = heads;  // later heads: unexecuted
      if (changes > 0 && config.pivot_penalty > 0.0) {
        n.score -= config.pivot_penalty * changes;  // back in the queue at its true score
        open.push(index);
        continue;
      }
    }
    if (nodes[index].depth == heads) {
      SafeChunk chunk;
      chunk.actions.assign(fill, fill + heads);
      for (int i = index; nodes[i].parent >= 0; i = nodes[i].parent)
        chunk.actions[nodes[nodes[i].parent].depth] = nodes[i].choice;
      chunk.score = nodes[index].score;
      chunk.end = nodes[index].state;
      chunk.outcome = nodes[index].outcome;
      chunk.direction_changes = nodes[index].changes;
      out.push_back(std::move(chunk));
      continue;
    }
    if (static_cast<int>(nodes.size()) + choices > config.max_nodes) continue;
    const int head = nodes[index].depth;
    const double score = nodes[index].score;
    for (int choice = 0; choice < choices; ++choice) {
      Node child{score + logits[head * choices + choice] - log_norm[head],
                 head + 1,
                 index,
                 choice,
                 false,
                 {},
                 Outcome::Running,
                 0};
      nodes.push_back(child);
      open.push(static_cast<int>(nodes.size()) - 1);
    }
  }
}

bool shield_chunk(const ParkingEnv& env, const ActionChunkingConfig& chunking, const float* logits,
                  int heads, int choices, const ShieldConfig& config, int* actions) {
  LookaheadState end;
  if (!is_crash(simulate_chunk(env, chunking, env.lookahead_state(), actions, heads, end)))
    return false;
  std::vector<SafeChunk> best;
  safe_chunks(env, chunking, logits, heads, choices, config, 1, actions, best);
  if (best.empty()) return false;
  std::copy(best.front().actions.begin(), best.front().actions.end(), actions);
  return true;
}

}  // namespace parkbench
