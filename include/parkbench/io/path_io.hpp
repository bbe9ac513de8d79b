#pragma once
// Reading and writing planned paths as JSON:
//   {"path": [{"x": 1.0, "y": 2.0, "heading": 0.5, "steer": 0.0, "direction": 1}, ...]}
// x, y in metres (rear axle, world frame), heading and steer in radians, direction +1 / -1.
// "steer" and "direction" are optional on reading (0 and +1).
#include <filesystem>
#include <string>
#include <vector>

#include "parkbench/core/path_point.hpp"

namespace parkbench::io {

//! Serialises a path (doubles written with full precision, so reading it back is exact).
std::string path_to_json(const std::vector<PathPoint>& path);
//! Parses a path document; throws parkbench::Error naming `source` and the JSON path.
std::vector<PathPoint> parse_path(const std::string& json_text, const std::string& source);
std::vector<PathPoint> load_path(const std::filesystem::path& file);
//! Writes atomically (temp file + rename).
void save_path(const std::vector<PathPoint>& path, const std::filesystem::path& file);

}  // namespace parkbench::io
