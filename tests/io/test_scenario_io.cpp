// Loader and writer of ParkBench scenario files: format traps, error messages, round trip.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/io/detail/polyline_ops.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

//! A minimal valid document: start at the origin heading +x, target 8 m ahead and 5 m left.
json minimal_doc() {
  return json::parse(R"({"Frames": {"0": {
    "PlanningRequest": {
      "m_startPosture": {"m_pose": [0.0, 0.0, 0.0]},
      "m_targetArea": {"m_targetPosture": {"m_pose": [8.0, 5.0, 1.5707963267948966]}}},
    "NfmAggregatedPolygonObjects": [
      {"nfmPolygonObjectNodes": [{"m_x": 0.0, "m_y": -3.0}, {"m_x": 1.0, "m_y": -3.0}]}]}}})");
}

Scenario parse(const json& doc, const LoaderConfig& config = {}) {
  return parse_scenario(doc.dump(), "mem.json", config);
}

json& objects(json& doc) { return doc["Frames"]["0"]["NfmAggregatedPolygonObjects"]; }
json& request(json& doc) { return doc["Frames"]["0"]["PlanningRequest"]; }

json polyline(std::initializer_list<std::pair<double, double>> nodes) {
  json out = json::array();
  for (const auto& [x, y] : nodes) out.push_back({{"m_x", x}, {"m_y", y}});
  return {{"nfmPolygonObjectNodes", out}};
}

//! Does any part of the segment lie inside (or on) the footprint placed at `pose`?
bool segment_touches(const Footprint& fp, const Pose& pose, const Point2& a, const Point2& b) {
  for (int k = 0; k <= 1000; ++k) {
    const double t = k / 1000.0;
    if (fp.contains_local(to_local(pose, {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)})))
      return true;
  }
  return false;
}

}  // namespace

TEST_CASE("a minimal document loads with interpolated points", "[scenario_io]") {
  const Scenario s = parse(minimal_doc());
  CHECK(s.name == "mem");
  CHECK(s.start.x == 0.0);
  CHECK(s.target.y == 5.0);
  REQUIRE(s.obstacles.size() == 1);
  CHECK(s.obstacle_points.size() == 11);  // 1 m at 0.1 m, both ends
  CHECK(s.obstacle_points.back().x == 1.0);
  CHECK(s.dropped_outliers == 0);
}

TEST_CASE("interpolation keeps shared nodes once and gaps below the spacing", "[scenario_io]") {
  Polyline line{{{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.25}, {1.0, 0.25}, {1.0, 1.0}}};
  std::vector<Point2> points;
  detail::interpolate_polyline(line, 0.1, points);
  CHECK(points.size() == 11 + 3 + 8);  // 1 m: 10 steps + start, 0.25 m: 3, 0.75 m: 8
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double gap = std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
    CHECK(gap > 0.0);
    CHECK(gap <= 0.1 + 1e-12);
  }
}

TEST_CASE("the second target spelling and the origin offsets are honoured", "[scenario_io]") {
  json doc = minimal_doc();
  request(doc).erase("m_targetArea");
  request(doc)["m_targetAreas"] =
      json::parse(R"({"m_targetPosture": [{"m_pose": [8.0, 5.0, 7.0]}]})");
  request(doc)["m_origin"] = {100.0, 50.0};
  doc["Frames"]["0"]["m_nfmOrigin"] = {99.0, 51.0};
  const Scenario s = parse(doc);
  CHECK(s.start.x == Approx(1.0));
  CHECK(s.start.y == Approx(-1.0));
  CHECK(s.target.x == Approx(9.0));
  CHECK(s.target.heading_rad == Approx(7.0 - 2.0 * kPi));  // normalised
  CHECK(s.obstacles[0].nodes[0].y == -3.0);                // obstacles carry no offset
}

TEST_CASE("far outliers are dropped and split their polyline", "[scenario_io]") {
  json doc = minimal_doc();
  objects(doc).push_back(polyline({{0.0, 5.0}, {5000.0, 5.0}, {2.0, 5.0}, {3.0, 5.0}}));
  const Scenario s = parse(doc);
  CHECK(s.dropped_outliers == 1);
  REQUIRE(s.obstacles.size() == 3);
  CHECK(s.obstacles[1].nodes.size() == 1);
  CHECK(s.obstacles[2].nodes.size() == 2);
  for (const Point2& p : s.obstacle_points) CHECK(std::abs(p.x) < 100.0);
}

TEST_CASE("the target footprint is cleared of points and polyline parts", "[scenario_io]") {
  json doc = minimal_doc();
  // A wall straight through the target (rear axle at (8, 5), heading +y) and one node inside.
  objects(doc).push_back(polyline({{5.0, 6.0}, {11.0, 6.0}, {11.0, 12.0}}));
  objects(doc).push_back(polyline({{8.0, 7.0}, {20.0, 7.0}}));
  const Footprint fp;
  SECTION("cleared") {
    const Scenario s = parse(doc);
    for (const Point2& p : s.obstacle_points) CHECK_FALSE(fp.contains_local(to_local(s.target, p)));
    std::size_t segments = 0;
    for (const Polyline& line : s.obstacles)
      for (std::size_t i = 1; i < line.nodes.size(); ++i, ++segments)
        CHECK_FALSE(segment_touches(fp, s.target, line.nodes[i - 1], line.nodes[i]));
    CHECK(s.obstacles.size() == 4);  // first wall kept, crossing wall split in two, one tail
    CHECK(segments == 5);
  }
  SECTION("not cleared") {
    LoaderConfig config;
    config.clear_target_footprint = false;
    const Scenario s = parse(doc, config);
    CHECK(s.obstacles.size() == 3);
  }
}

TEST_CASE("clipping agrees with dense sampling", "[scenario_io][property]") {
  const std::uint64_t seed = 20240611;
  INFO("seed " << seed);
  Rng rng(seed);
  const Footprint fp;
  const Pose pose{1.0, 2.0, 0.7};
  const detail::ConvexRegion region(fp.vertices_at(pose), 0.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Point2 a{rng.uniform(-6, 8), rng.uniform(-4, 8)},
        b{rng.uniform(-6, 8), rng.uniform(-4, 8)};
    std::vector<Polyline> lines{{{a, b}}};
    detail::cut_polylines(lines, region);
    for (const Polyline& line : lines)
      for (std::size_t i = 1; i < line.nodes.size(); ++i) {
        // Shrink by 1e-7 at both ends: the cut points lie exactly on the boundary.
        const Point2 p = line.nodes[i - 1], q = line.nodes[i];
        const double len = std::hypot(q.x - p.x, q.y - p.y);
        if (len < 1e-6) continue;
        const double e = 1e-7 / len;
        const Point2 p2{p.x + e * (q.x - p.x), p.y + e * (q.y - p.y)};
        const Point2 q2{q.x - e * (q.x - p.x), q.y - e * (q.y - p.y)};
        CHECK_FALSE(segment_touches(fp, pose, p2, q2));
      }
    // Nothing outside is lost: total kept length + inside length = original length.
    double kept = 0.0;
    for (const Polyline& line : lines)
      for (std::size_t i = 1; i < line.nodes.size(); ++i)
        kept += std::hypot(line.nodes[i].x - line.nodes[i - 1].x,
                           line.nodes[i].y - line.nodes[i - 1].y);
    int inside = 0;
    for (int k = 0; k < 10000; ++k) {
      const double t = (k + 0.5) / 10000.0;
      inside += fp.contains_local(to_local(pose, {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}));
    }
    const double total = std::hypot(b.x - a.x, b.y - a.y);
    CHECK(kept == Approx(total * (1.0 - inside / 10000.0)).margin(total * 2e-4 + 1e-9));
  }
}

TEST_CASE("bad input names the file, the JSON path and the value", "[scenario_io][errors]") {
  json doc = minimal_doc();
  SECTION("malformed") {
    REQUIRE_THROWS_WITH(parse_scenario("{\"Frames\": [1, 2", "foo.json"),
                        Catch::Contains("foo.json: malformed JSON") && Catch::Contains("byte"));
    REQUIRE_THROWS_WITH(parse_scenario("", "foo.json"), Catch::Contains("malformed JSON"));
  }
  SECTION("truncated") {
    const std::string text = doc.dump();
    REQUIRE_THROWS_WITH(parse_scenario(text.substr(0, text.size() / 2), "foo.json"),
                        Catch::Contains("malformed JSON"));
  }
  SECTION("string instead of a number") {
    request(doc)["m_startPosture"]["m_pose"][2] = "abc";
    REQUIRE_THROWS_WITH(parse(doc), Catch::Contains("mem.json: Frames/0/PlanningRequest/"
                                                    "m_startPosture/m_pose[2]: expected a finite "
                                                    "number, got \"abc\""));
  }
  SECTION("nan as a string and an overflowing literal") {
    objects(doc)[0]["nfmPolygonObjectNodes"][1]["m_y"] = "nan";
    REQUIRE_THROWS_WITH(parse(doc), Catch::Contains("NfmAggregatedPolygonObjects[0]/"
                                                    "nfmPolygonObjectNodes[1]/m_y") &&
                                        Catch::Contains("\"nan\""));
    std::string text = minimal_doc().dump();
    text.replace(text.find("[8.0"), 4, "[1e999");
    REQUIRE_THROWS_WITH(parse_scenario(text, "foo.json"),
                        Catch::Contains("malformed JSON") && Catch::Contains("overflow"));
  }
  SECTION("missing fields") {
    request(doc).erase("m_startPosture");
    REQUIRE_THROWS_WITH(parse(doc), Catch::Contains("Frames/0/PlanningRequest: missing key "
                                                    "'m_startPosture'"));
    doc = minimal_doc();
    request(doc).erase("m_targetArea");
    REQUIRE_THROWS_WITH(parse(doc), Catch::Contains("m_targetAreas"));
    doc = minimal_doc();
    request(doc)["m_targetArea"]["m_targetPosture"]["m_pose"] = {1.0, 2.0};
    REQUIRE_THROWS_WITH(parse(doc), Catch::Contains("m_pose: expected at least 3 elements, got 2"));
    REQUIRE_THROWS_WITH(parse_scenario("[1]", "foo.json"),
                        Catch::Contains("<root>: expected an object"));
  }
  SECTION("wrong types") {
    objects(doc) = json::object();
    REQUIRE_THROWS_WITH(parse(doc),
                        Catch::Contains("NfmAggregatedPolygonObjects: expected an array"));
  }
  SECTION("no obstacles") {
    objects(doc) = json::array();
    REQUIRE_THROWS_WITH(parse(doc), Catch::Contains("no obstacles left"));
    objects(doc).push_back(polyline({{9000.0, 9000.0}}));
    REQUIRE_THROWS_WITH(parse(doc), Catch::Contains("no obstacles left"));
  }
  SECTION("absurd coordinates") {
    request(doc)["m_origin"] = {3e7, 0.0};
    REQUIRE_THROWS_WITH(parse(doc), Catch::Contains("absurd coordinate"));
    doc = minimal_doc();
    objects(doc)[0]["nfmPolygonObjectNodes"][0]["m_x"] = -2e7;
    REQUIRE_THROWS_WITH(parse(doc), Catch::Contains("nfmPolygonObjectNodes[0]: absurd coordinate"));
  }
  SECTION("files and folders") {
    REQUIRE_THROWS_WITH(load_scenario("/nonexistent/foo.json"),
                        Catch::Contains("/nonexistent/foo.json: no such scenario file"));
    const fs::path empty = fs::temp_directory_path() / "parkbench_test_empty_dir";
    fs::create_directories(empty);
    REQUIRE_THROWS_WITH(load_scenario_dir(empty), Catch::Contains("holds no *.json"));
    REQUIRE_THROWS_WITH(load_scenario_dir("/nonexistent"),
                        Catch::Contains("no such scenario folder"));
  }
  SECTION("bad config") {
    LoaderConfig config;
    config.point_spacing_m = 0.0;
    REQUIRE_THROWS_WITH(parse(doc, config), Catch::Contains("LoaderConfig.point_spacing_m = 0"));
  }
}

TEST_CASE("save then load gives the same scenario", "[scenario_io]") {
  const auto files = test::real_scene_files();
  REQUIRE(!files.empty());
  const fs::path out = fs::temp_directory_path() / "parkbench_test_roundtrip.json";
  for (bool clear : {false, true}) {
    LoaderConfig config;
    config.clear_target_footprint = clear;
    for (const fs::path& file : {files.front(), files.back()}) {
      INFO(file << " clear=" << clear);
      const Scenario a = load_scenario(file, config);
      save_scenario(a, out);
      const Scenario b = load_scenario(out, config);
      CHECK(b.name == "parkbench_test_roundtrip");
      CHECK(std::abs(a.start.x - b.start.x) < 1e-9);
      CHECK(std::abs(a.start.heading_rad - b.start.heading_rad) < 1e-9);
      CHECK(std::abs(a.target.y - b.target.y) < 1e-9);
      REQUIRE(a.obstacles.size() == b.obstacles.size());
      for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
        REQUIRE(a.obstacles[i].nodes.size() == b.obstacles[i].nodes.size());
        for (std::size_t k = 0; k < a.obstacles[i].nodes.size(); ++k) {
          CHECK(std::abs(a.obstacles[i].nodes[k].x - b.obstacles[i].nodes[k].x) < 1e-9);
          CHECK(std::abs(a.obstacles[i].nodes[k].y - b.obstacles[i].nodes[k].y) < 1e-9);
        }
      }
      if (!clear) {  // cleared points come from the uncut polylines, so only compare uncut
        REQUIRE(a.obstacle_points.size() == b.obstacle_points.size());
        for (std::size_t i = 0; i < a.obstacle_points.size(); ++i)
          CHECK(std::abs(a.obstacle_points[i].x - b.obstacle_points[i].x) < 1e-9);
      }
    }
  }
  fs::remove(out);
}

TEST_CASE("default_scenario_dir prefers PARKBENCH_DATA", "[scenario_io]") {
  const char* old = std::getenv("PARKBENCH_DATA");
  const std::string saved = old ? old : "";
  ::setenv("PARKBENCH_DATA", "/some/where", 1);
  CHECK(default_scenario_dir() == fs::path("/some/where"));
  ::unsetenv("PARKBENCH_DATA");
  const fs::path fallback = default_scenario_dir("my_fallback");
  CHECK((fallback == "my_fallback" || fs::is_directory(fallback)));
  if (old) ::setenv("PARKBENCH_DATA", saved.c_str(), 1);
}
