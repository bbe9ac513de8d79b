#include "chunk_enumeration.hpp"

#include <algorithm>
#include <queue>
#include <utility>

namespace parkbench::detail {

void append_primitives(const ActionChunkingConfig& chunking, const int* actions, int heads,
                       std::vector<int>& out) {
  const int repeats = chunking.mode == ChunkMode::Sequence ? 1 : chunking.horizon;
  for (int head = 0; head < heads; ++head)
    for (int k = 0; k < repeats; ++k) out.push_back(actions[head]);
}

void most_probable_chunks(const float* logits, int heads, int choices, int count,
                          std::vector<std::vector<int>>& out) {
  out.clear();
  std::vector<std::vector<int>> order(static_cast<std::size_t>(heads));
  for (int head = 0; head < heads; ++head) {
    std::vector<int>& o = order[static_cast<std::size_t>(head)];
    o.resize(static_cast<std::size_t>(choices));
    for (int c = 0; c < choices; ++c) o[static_cast<std::size_t>(c)] = c;
    const float* z = logits + head * choices;
    std::stable_sort(o.begin(), o.end(), [z](int x, int y) { return z[x] > z[y]; });
  }
  struct Tuple {
    double score;
    std::vector<int> rank;  // per head, the position in `order`
  };
  auto score = [&](const std::vector<int>& rank) {
    double sum = 0.0;
    for (int head = 0; head < heads; ++head)
      sum += logits[head * choices +
                    order[static_cast<std::size_t>(head)][static_cast<std::size_t>(rank[head])]];
    return sum;
  };
  auto later = [](const Tuple& a, const Tuple& b) {
    return a.score < b.score || (a.score == b.score && a.rank > b.rank);
  };
  std::priority_queue<Tuple, std::vector<Tuple>, decltype(later)> open(later);
  std::vector<std::vector<int>> seen;
  std::vector<int> first(static_cast<std::size_t>(heads), 0);
  open.push({score(first), first});
  seen.push_back(first);
  while (!open.empty() && static_cast<int>(out.size()) < count) {
    const Tuple best = open.top();
    open.pop();
    std::vector<int> chunk(static_cast<std::size_t>(heads));
    for (int head = 0; head < heads; ++head)
      chunk[static_cast<std::size_t>(head)] =
          order[static_cast<std::size_t>(head)][static_cast<std::size_t>(best.rank[head])];
    out.push_back(std::move(chunk));
    for (int head = 0; head < heads; ++head) {
      if (best.rank[head] + 1 >= choices) continue;
      std::vector<int> next = best.rank;
      ++next[static_cast<std::size_t>(head)];
      if (std::find(seen.begin(), seen.end(), next) != seen.end()) continue;
      seen.push_back(next);
      open.push({score(next), next});
    }
  }
}

}  // namespace parkbench::detail
