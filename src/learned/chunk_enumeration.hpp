#pragma once
// The policy's action chunks as the tree search (rl_search.cpp) enumerates and replays them.
#include <vector>

#include "parkbench/env/action_chunking.hpp"

namespace parkbench::detail {

//! The primitives a chunk executes, in order (Repeat mode holds each head `horizon` steps).
void append_primitives(const ActionChunkingConfig& chunking, const int* actions, int heads,
                       std::vector<int>& out);

//! The `count` most probable chunks under independent per-head logits, most probable first
//! (ties: the lower choice indices first): a best-first walk over index tuples into each head's
//! choices sorted by probability, as for the k best sums of sorted lists.
void most_probable_chunks(const float* logits, int heads, int choices, int count,
                          std::vector<std::vector<int>>& out);

}  // namespace parkbench::detail
