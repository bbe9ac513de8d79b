#include "parkbench/io/path_io.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"

namespace parkbench::io {
namespace {

using nlohmann::json;

double read_number(const json& object, const char* key, const std::string& where, bool required,
                   double fallback) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (required) throw Error(where + ": missing key '" + key + "'");
    return fallback;
  }
  if (!it->is_number() || !std::isfinite(it->get<double>()))
    throw Error(where + "/" + key + ": expected a finite number, got " + it->dump());
  return it->get<double>();
}

}  // namespace

std::string path_to_json(const std::vector<PathPoint>& path) {
  json points = json::array();
  for (const PathPoint& p : path)
    points.push_back({{"x", p.pose.x},
                      {"y", p.pose.y},
                      {"heading", p.pose.heading_rad},
                      {"steer", p.steer_rad},
                      {"direction", p.direction}});
  return json{{"path", std::move(points)}}.dump(1) + "\n";
}

std::vector<PathPoint> parse_path(const std::string& json_text, const std::string& source) {
  const json document = parse_json(json_text, source);
  if (!document.is_object() || !document.contains("path"))
    throw Error(source + ": expected an object with key 'path'");
  const json& points = document["path"];
  if (!points.is_array()) throw Error(source + ": path: expected an array, got " + points.dump());
  std::vector<PathPoint> path;
  path.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string where = source + ": path[" + std::to_string(i) + "]";
    const json& p = points[i];
    if (!p.is_object()) throw Error(where + ": expected an object, got " + p.dump());
    PathPoint point;
    point.pose.x = read_number(p, "x", where, true, 0.0);
    point.pose.y = read_number(p, "y", where, true, 0.0);
    point.pose.heading_rad = read_number(p, "heading", where, true, 0.0);
    point.steer_rad = read_number(p, "steer", where, false, 0.0);
    const double direction = read_number(p, "direction", where, false, 1.0);
    if (direction != 1.0 && direction != -1.0)
      throw Error(where + "/direction: expected +1 or -1, got " + p["direction"].dump());
    point.direction = static_cast<int>(direction);
    path.push_back(point);
  }
  return path;
}

std::vector<PathPoint> load_path(const std::filesystem::path& file) {
  return parse_path(read_file(file, kMaxJsonBytes), file.string());
}

void save_path(const std::vector<PathPoint>& path, const std::filesystem::path& file) {
  write_file_atomically(file, path_to_json(path));
}

}  // namespace parkbench::io
