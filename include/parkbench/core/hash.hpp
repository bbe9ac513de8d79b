#pragma once
// The project's two hashes, each written once: FNV-1a (64-bit) for checksums of files and keys of
// names, and splitmix64 for deriving independent seeds. Both are fixed algorithms: a checkpoint's
// checksum or a scene's seed must not change when the code around them does.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace parkbench {

inline constexpr std::uint64_t kFnvOffsetBasis = 0xcbf29ce484222325ULL;

//! FNV-1a over `size` bytes, continuing from `hash`, so that a stream hashes chunk by chunk.
inline std::uint64_t fnv1a(const void* data, std::size_t size,
                           std::uint64_t hash = kFnvOffsetBasis) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

//! FNV-1a of a text's bytes.
inline std::uint64_t fnv1a(std::string_view text, std::uint64_t hash = kFnvOffsetBasis) {
  return fnv1a(text.data(), text.size(), hash);
}

//! splitmix64's finaliser: a bijective mix, so distinct inputs give distinct outputs.
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

//! One step of splitmix64 from state `x`: the golden-ratio increment, then the finaliser.
inline std::uint64_t splitmix64(std::uint64_t x) { return mix64(x + 0x9E3779B97F4A7C15ULL); }

}  // namespace parkbench
