#pragma once
// Seed ranges reserved per purpose, so that training, validation and test scenes never overlap:
// a generated set's seed must lie in exactly one range (docs/generator.md). They live in core, not
// in the generator, because a training config is checked against them without generating a scene.
#include <cstdint>

namespace parkbench {

inline constexpr std::uint64_t kTrainSeedBegin = 0;
inline constexpr std::uint64_t kValidationSeedBegin = 1'000'000;
inline constexpr std::uint64_t kTestSeedBegin = 2'000'000;
inline constexpr std::uint64_t kSeedEnd = 3'000'000;

//! The most scenes one generated set may have, wherever a set is asked for: the command line, a
//! suite file, a training config.
inline constexpr int kMaxSetScenes = 1'000'000;

}  // namespace parkbench
