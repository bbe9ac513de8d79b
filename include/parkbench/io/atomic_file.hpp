#pragma once
// Writing files so that an interrupted run never leaves a half-written one behind.
#include <filesystem>
#include <string>

namespace parkbench::io {

//! Writes `contents` to `path` via a temp file in the same folder and a rename.
//! Throws parkbench::Error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);
//! Reads a whole file; throws parkbench::Error naming the path if it cannot be read.
std::string read_file(const std::filesystem::path& path);

}  // namespace parkbench::io
