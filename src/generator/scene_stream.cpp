// A per-episode stream of generated training scenes.
#include "parkbench/generator/scene_stream.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "parkbench/core/error.hpp"
#include "parkbench/env/thread_pool.hpp"
#include "parkbench/generator/scene_mirror.hpp"
#include "parkbench/generator/solvability.hpp"
#include "scene_builder.hpp"

namespace parkbench::generator {

namespace {
constexpr std::uint64_t kMirrorTag = 0x6d6972726f72ULL;  // "mirror"
}  // namespace

SceneStream::SceneStream(GeneratorConfig config, StreamRequest request)
    : config_(std::move(config)), request_(std::move(request)) {
  config_.validate();
  level_ = config_.level_name(request_.family, request_.level);
  (void)config_.level(request_.family, level_);  // throws naming the known levels
  if (request_.seed < kTrainSeedBegin || request_.seed >= kValidationSeedBegin)
    throw Error("scene stream: seed " + std::to_string(request_.seed) +
                " lies outside the training range [" + std::to_string(kTrainSeedBegin) + ", " +
                std::to_string(kValidationSeedBegin) + "); a stream is for training only");
  if (!(request_.mirror_share >= 0.0 && request_.mirror_share <= 1.0))
    throw Error("scene stream: mirror_share = " + std::to_string(request_.mirror_share) +
                " must be in [0, 1]");
}

Scenario SceneStream::scene(std::uint64_t episode) const {
  if (episode > std::numeric_limits<std::size_t>::max() / kStreamTries - 1)
    throw Error("scene stream: episode " + std::to_string(episode) + " is out of range");
  const std::string& preset = config_.level(request_.family, level_).check_hybrid_preset;
  for (std::uint64_t j = 0; j < kStreamTries; ++j) {
    const auto index = static_cast<std::size_t>(episode * kStreamTries + j);
    Scenario candidate = generate_scene(config_, request_.family, level_, request_.seed, index);
    if (request_.check_solvable && !check_solvable(candidate, config_, preset).solved) continue;
    if (request_.mirror_share > 0.0) {
      Rng rng(detail::mix64(request_.seed ^ detail::mix64(episode ^ kMirrorTag)));
      if (rng.uniform() < request_.mirror_share) return mirror_scene(candidate);
    }
    return candidate;
  }
  throw Error("scene stream: none of episode " + std::to_string(episode) + "'s " +
              std::to_string(kStreamTries) + " candidates of " + to_string(request_.family) + "/" +
              level_ + " passed the solvability check; the level is too hard for its budgets");
}

std::vector<Scenario> SceneStream::scenes(std::uint64_t first, int count, int threads) const {
  if (count < 0) throw Error("scene stream: count = " + std::to_string(count) + " must be >= 0");
  if (threads < 1 || threads > 256)
    throw Error("scene stream: threads = " + std::to_string(threads) + " must be in [1, 256]");
  std::vector<Scenario> out(static_cast<std::size_t>(count));
  ThreadPool pool(threads);
  auto make = [&](int i) {
    out[static_cast<std::size_t>(i)] = scene(first + static_cast<std::uint64_t>(i));
  };
  pool.parallel_for(count, make);
  return out;
}

}  // namespace parkbench::generator
