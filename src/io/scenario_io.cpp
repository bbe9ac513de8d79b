// ParkBench loader and writer. The format and its traps are described in
// shared/parkbench/README.md; every rejection names the file and the JSON path.
#include "parkbench/io/scenario_io.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/core/limits.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/detail/polyline_ops.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/io/tpcap_io.hpp"

namespace parkbench {
namespace {

using nlohmann::json;

//! Coordinates beyond this after the origin offsets are treated as corrupt data [m].
constexpr double kAbsurdCoordinate_m = 1e7;
//! The target is cleared with a footprint grown by this much, so that no kept obstacle part
//! even touches the exact footprint (boundary contact counts as a collision) [m].
constexpr double kClearMargin_m = 1e-3;

std::string short_dump(const json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

//! A JSON value together with its path, for error messages.
struct Node {
  const json& value;
  std::string path;
  const std::string& source;

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(source + ": " + (path.empty() ? std::string("<root>") : path) + ": " + what);
  }
  Node child(const std::string& key) const {
    if (!value.is_object()) fail("expected an object, got " + short_dump(value));
    const auto it = value.find(key);
    if (it == value.end()) fail("missing key '" + key + "'");
    return {*it, path.empty() ? key : path + "/" + key, source};
  }
  const json* find(const std::string& key) const {
    if (!value.is_object()) fail("expected an object, got " + short_dump(value));
    const auto it = value.find(key);
    return it == value.end() ? nullptr : &*it;
  }
  Node at(std::size_t index) const {
    return {value[index], path + "[" + std::to_string(index) + "]", source};
  }
  const json& array(std::size_t min_size = 0) const {
    if (!value.is_array()) fail("expected an array, got " + short_dump(value));
    if (value.size() < min_size)
      fail("expected at least " + std::to_string(min_size) + " elements, got " +
           std::to_string(value.size()));
    return value;
  }
  double number() const {
    if (!value.is_number()) fail("expected a finite number, got " + short_dump(value));
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail("expected a finite number, got " + short_dump(value));
    return x;
  }
};

Point2 read_xy(const Node& array_node) {
  array_node.array(2);
  return {array_node.at(0).number(), array_node.at(1).number()};
}

Pose read_pose(const Node& parent) {
  const Node pose = parent.child("m_pose");
  pose.array(3);
  return {pose.at(0).number(), pose.at(1).number(), normalize_angle(pose.at(2).number())};
}

//! Both spellings of the target occur in ParkBench.
Pose read_target(const Node& request) {
  if (request.find("m_targetArea"))
    return read_pose(request.child("m_targetArea").child("m_targetPosture"));
  if (request.find("m_targetAreas")) {
    const Node postures = request.child("m_targetAreas").child("m_targetPosture");
    postures.array(1);
    return read_pose(postures.at(0));
  }
  request.fail("missing key 'm_targetArea' (or 'm_targetAreas')");
}

void check_coordinate(const Node& where, const Point2& p) {
  if (std::abs(p.x) > kAbsurdCoordinate_m || std::abs(p.y) > kAbsurdCoordinate_m)
    where.fail("absurd coordinate (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
               "), |x| or |y| > 1e7 m");
}

double distance(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

void require_number(bool ok, const char* field, double value, const char* reason) {
  if (!ok) throw Error(detail::field_message("LoaderConfig", field, value, reason));
}

json point_json(const Point2& p) { return json::array({p.x, p.y}); }

}  // namespace

void LoaderConfig::validate() const {
  require_number(
      std::isfinite(point_spacing_m) && point_spacing_m >= 0.005 && point_spacing_m <= 10.0,
      "point_spacing_m", point_spacing_m, "must be in [0.005, 10]");
  require_number(std::isfinite(outlier_radius_m) && outlier_radius_m > 0.0, "outlier_radius_m",
                 outlier_radius_m, "must be finite and > 0");
  vehicle.validate();
}

Scenario parse_scenario(const std::string& json_text, const std::string& source,
                        const LoaderConfig& config) {
  config.validate();
  const json document = io::parse_json(json_text, source);
  const Node root{document, "", source};
  const Node frame = root.child("Frames").child("0");
  const Node request = frame.child("PlanningRequest");

  Scenario scenario;
  scenario.name = std::filesystem::path(source).stem().string();
  scenario.source_path = source;
  Pose start = read_pose(request.child("m_startPosture"));
  Pose target = read_target(request);

  // Poses live in the planning frame; obstacles in the NFM frame. Shift the poses.
  Point2 offset{0.0, 0.0};
  if (request.find("m_origin")) {
    const Point2 origin = read_xy(request.child("m_origin"));
    offset.x += origin.x;
    offset.y += origin.y;
  }
  if (frame.find("m_nfmOrigin")) {
    const Point2 nfm = read_xy(frame.child("m_nfmOrigin"));
    offset.x -= nfm.x;
    offset.y -= nfm.y;
  }
  start.x += offset.x;
  start.y += offset.y;
  target.x += offset.x;
  target.y += offset.y;
  check_coordinate(request.child("m_startPosture").child("m_pose"), {start.x, start.y});
  check_coordinate(request, {target.x, target.y});
  scenario.start = start;
  scenario.target = target;

  // Obstacles; nodes far from both start and target are outliers and split their polyline.
  const Node objects = frame.child("NfmAggregatedPolygonObjects");
  const Point2 start_xy{start.x, start.y}, target_xy{target.x, target.y};
  for (std::size_t i = 0; i < objects.array().size(); ++i) {
    const Node nodes = objects.at(i).child("nfmPolygonObjectNodes");
    Polyline current;
    for (std::size_t k = 0; k < nodes.array().size(); ++k) {
      const Node node = nodes.at(k);
      const Point2 p{node.child("m_x").number(), node.child("m_y").number()};
      check_coordinate(node, p);
      if (distance(p, start_xy) > config.outlier_radius_m &&
          distance(p, target_xy) > config.outlier_radius_m) {
        ++scenario.dropped_outliers;
        if (!current.nodes.empty()) scenario.obstacles.push_back(std::move(current));
        current = Polyline{};
        continue;
      }
      current.nodes.push_back(p);
    }
    if (!current.nodes.empty()) scenario.obstacles.push_back(std::move(current));
  }
  if (scenario.dropped_outliers > 0)
    spdlog::warn("{}: dropped {} obstacle node(s) farther than {} m from start and target", source,
                 scenario.dropped_outliers, config.outlier_radius_m);

  const std::size_t cut = detail::interpolate_and_clear(scenario, config);
  if (cut > 0) spdlog::debug("{}: cut {} polyline(s) out of the target footprint", source, cut);
  if (scenario.obstacles.empty() && scenario.obstacle_points.empty())
    objects.fail("no obstacles left after loading (empty list, or all dropped as outliers)");
  return scenario;
}

namespace detail {
std::size_t interpolate_and_clear(Scenario& scenario, const LoaderConfig& config) {
  // Counted first, so that a hostile file (long polylines, a tiny spacing) fails before it
  // allocates (limits.hpp).
  double count = 0.0;
  for (const Polyline& line : scenario.obstacles)
    count += interpolated_point_count(line, config.point_spacing_m);
  if (count > static_cast<double>(kMaxObstaclePoints))
    throw Error((scenario.source_path.empty() ? scenario.name : scenario.source_path) +
                ": the polylines make " + std::to_string(static_cast<long long>(count)) +
                " obstacle points at a spacing of " + std::to_string(config.point_spacing_m) +
                " m, more than the limit of " + std::to_string(kMaxObstaclePoints));
  // Points from the uncut polylines, then clearing, as the reference loader does.
  for (const Polyline& line : scenario.obstacles)
    interpolate_polyline(line, config.point_spacing_m, scenario.obstacle_points);
  if (!config.clear_target_footprint) return 0;
  const Footprint footprint(config.vehicle);
  const ConvexRegion region(footprint.vertices_at(scenario.target), kClearMargin_m);
  auto& points = scenario.obstacle_points;
  points.erase(std::remove_if(points.begin(), points.end(),
                              [&](const Point2& p) { return region.contains(p); }),
               points.end());
  return cut_polylines(scenario.obstacles, region);
}
}  // namespace detail

namespace {
bool is_tpcap_file(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".csv";
}
}  // namespace

Scenario load_scenario(const std::filesystem::path& file, const LoaderConfig& config) {
  if (!std::filesystem::is_regular_file(file))
    throw Error(file.string() + ": no such scenario file");
  if (is_tpcap_file(file)) return io::load_tpcap(file, config);
  return parse_scenario(io::read_file(file, io::kMaxJsonBytes), file.string(), config);
}

std::vector<Scenario> load_scenario_dir(const std::filesystem::path& dir,
                                        const LoaderConfig& config) {
  if (!std::filesystem::is_directory(dir)) throw Error(dir.string() + ": no such scenario folder");
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file() &&
        (entry.path().extension() == ".json" || is_tpcap_file(entry.path())))
      files.push_back(entry.path());
  if (files.empty())
    throw Error(dir.string() +
                ": folder holds no *.json (ParkBench) or *.csv (TPCAP) scenario files");
  std::sort(files.begin(), files.end());
  std::vector<Scenario> scenarios;
  scenarios.reserve(files.size());
  for (const auto& file : files) scenarios.push_back(load_scenario(file, config));
  return scenarios;
}

std::string scenario_to_json(const Scenario& scenario) {
  json objects = json::array();
  for (const Polyline& line : scenario.obstacles) {
    json nodes = json::array();
    for (const Point2& p : line.nodes) nodes.push_back({{"m_x", p.x}, {"m_y", p.y}});
    objects.push_back({{"nfmPolygonObjectNodes", std::move(nodes)}});
  }
  auto pose = [](const Pose& p) { return json::array({p.x, p.y, p.heading_rad}); };
  json request = {
      {"m_origin", point_json({0.0, 0.0})},
      {"m_startPosture", {{"m_pose", pose(scenario.start)}, {"m_curvature", 0.0}}},
      {"m_targetArea",
       {{"m_targetPosture", {{"m_pose", pose(scenario.target)}, {"m_curvature", 0.0}}}}},
  };
  json document = {
      {"Frames",
       {{"0",
         {{"PlanningRequest", std::move(request)},
          {"m_nfmOrigin", point_json({0.0, 0.0})},
          {"NfmAggregatedPolygonObjects", std::move(objects)}}}}},
  };
  // nlohmann writes doubles with max_digits10, so a load after a save is exact.
  return document.dump(1, '\t') + "\n";
}

void save_scenario(const Scenario& scenario, const std::filesystem::path& file) {
  io::write_file_atomically(file, scenario_to_json(scenario));
}

std::filesystem::path default_scenario_dir(const std::filesystem::path& fallback) {
  if (const char* env = std::getenv("PARKBENCH_DATA"); env && *env) return env;
  for (const std::filesystem::path& folder :
       {std::filesystem::path("data") / "parkbench" / "rear_in",
        std::filesystem::path("..") / "shared" / "parkbench" / "rear_in"})
    if (std::filesystem::is_directory(folder)) return folder;
  return fallback;
}

}  // namespace parkbench
