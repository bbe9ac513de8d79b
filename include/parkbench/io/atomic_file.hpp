#pragma once
// Writing files so that an interrupted run never leaves a half-written one behind.
#include <cstddef>
#include <filesystem>
#include <string>

namespace parkbench::io {

//! Writes `contents` to `path` via a temp file in the same folder and a rename.
//! Throws parkbench::Error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);
//! Largest file read_file() accepts [bytes]: every input parkbench reads (scenes, configs,
//! checkpoints, paths) is far smaller, and a mistaken multi-GB file must fail, not exhaust memory.
inline constexpr std::size_t kMaxReadBytes = std::size_t{256} << 20;

//! Reads a whole file; throws parkbench::Error naming the path if it cannot be read or is
//! larger than `max_bytes` (checked before reading for a regular file, while reading otherwise).
std::string read_file(const std::filesystem::path& path, std::size_t max_bytes = kMaxReadBytes);

}  // namespace parkbench::io
