#pragma once
// The one way parkbench parses JSON text: with limits that keep hostile files from crashing or
// exhausting the process. nlohmann::json parses and destroys deep nesting iteratively, but its
// copy constructor and dump() recurse once per level: 100,000 nested arrays overflow the stack
// in the first copy or error message. So nesting is checked on the raw text, before parsing.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace parkbench::io {

//! Deepest nesting of arrays and objects accepted. ParkBench scenes nest 9 deep, configs and
//! checkpoints' embedded configs 4.
inline constexpr int kMaxJsonDepth = 64;
//! Largest JSON text accepted [bytes]; the JSON readers also pass it to read_file(), so a larger
//! file is refused before it is read. The parsed document takes up to ~18x the text (measured:
//! docs/reliability.md), so this bounds one parse at ~0.6 GB; real scenes are < 0.25 MB.
inline constexpr std::size_t kMaxJsonBytes = std::size_t{32} << 20;

//! Throws parkbench::Error naming `source` if `text` is longer than kMaxJsonBytes or nests
//! arrays / objects deeper than kMaxJsonDepth (brackets inside strings do not count).
void check_json_limits(std::string_view text, const std::string& source);

//! check_json_limits, then nlohmann::json::parse; a syntax error becomes a parkbench::Error
//! naming `source` and the byte offset.
nlohmann::json parse_json(std::string_view text, const std::string& source);

}  // namespace parkbench::io
