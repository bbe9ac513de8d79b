#pragma once
// Shared by the fuzzers: quiet logging, and the rule every fuzzer checks: bad input may only
// ever end in a parkbench::Error (anything else escapes and libFuzzer reports it as a crash).
#include <spdlog/spdlog.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace parkbench::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

//! The loaders warn about dropped outliers and the like: noise at a million inputs a minute.
inline void quiet() { spdlog::set_level(spdlog::level::off); }

}  // namespace parkbench::fuzz
