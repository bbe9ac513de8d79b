// TPCAP case loader: the 20 shared cases (skipped when the copy is absent), each trap of
// shared/tpcap/README.md, and the rejection of bad rows.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/io/tpcap_io.hpp"
#include "test_support.hpp"

using namespace parkbench;
namespace fs = std::filesystem;

namespace {

//! Per case (README, "Per-case summary"): obstacles, vertices, start-goal distance [m].
struct Expected {
  std::size_t obstacles, vertices;
  double distance_m;
};
const Expected kCases[20] = {{3, 12, 4.8},   {3, 12, 13.7},   {3, 12, 9.8},    {33, 132, 3.5},
                             {53, 212, 7.3}, {29, 116, 13.2}, {3, 12, 6.0},    {3, 12, 10.3},
                             {2, 8, 19.2},   {5, 23, 24.7},   {5, 25, 30.2},   {5, 22, 22.9},
                             {4, 16, 7.1},   {4, 16, 11.4},   {4, 16, 8.7},    {11, 54, 7.8},
                             {10, 67, 7.1},  {12, 88, 5.5},   {37, 353, 38.5}, {16, 88, 19.5}};

fs::path case_file(int k) { return test::tpcap_dir() / ("Case" + std::to_string(k) + ".csv"); }
LoaderConfig tpcap_car() {
  LoaderConfig c;
  c.vehicle = VehicleParams::tpcap();
  return c;
}

//! A unit-ish square obstacle 5 m ahead of the start; goal 10 m ahead.
const std::string kSquare = "0,0,0,10,0,0,1,4,4,-1,6,-1,6,1,4,1\r\n";

Scenario parse_tpcap(const std::string& text, const LoaderConfig& config = {}) {
  return io::parse_tpcap(text, "mem.csv", config);
}

}  // namespace

TEST_CASE("all 20 TPCAP cases load with the counts of the README", "[tpcap]") {
  if (test::dataset_files(test::Dataset::Tpcap).empty()) return;
  const Footprint car(VehicleParams::tpcap());
  for (int k = 1; k <= 20; ++k) {
    INFO("Case" << k);
    const Expected& e = kCases[k - 1];
    const io::TpcapCase raw = io::parse_tpcap_case(io::read_file(case_file(k)), "x.csv");
    CHECK(raw.polygons.size() == e.obstacles);
    std::size_t vertices = 0;
    for (const auto& p : raw.polygons) vertices += p.size();
    CHECK(vertices == e.vertices);

    const Scenario s = io::load_tpcap(case_file(k), tpcap_car());
    CHECK(s.name == "Case" + std::to_string(k));
    CHECK(s.target.x == 0.0);  // the local origin is the goal
    CHECK(s.target.y == 0.0);
    CHECK(std::abs(s.start.heading_rad) <= kPi);
    CHECK(std::abs(s.target.heading_rad) <= kPi);
    CHECK(std::hypot(s.start.x, s.start.y) == Approx(e.distance_m).margin(0.05));
    // The TPCAP car fits its goal: nothing is cut, every polygon is one closed polyline.
    REQUIRE(s.obstacles.size() == e.obstacles);
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
      const auto& p = raw.polygons[i];
      const bool closed_in_file = p.front().x == p.back().x && p.front().y == p.back().y;
      CHECK(s.obstacles[i].nodes.size() == p.size() + (closed_in_file ? 0 : 1));
      CHECK(s.obstacles[i].nodes.front().x == s.obstacles[i].nodes.back().x);
      CHECK(s.obstacles[i].nodes.front().y == s.obstacles[i].nodes.back().y);
    }
    for (const Point2& p : s.obstacle_points)
      CHECK_FALSE(car.contains_local(to_local(s.target, p)));
    const CollisionChecker checker(s, VehicleParams::tpcap());
    CHECK_FALSE(checker.collides(s.target));
  }
}

TEST_CASE("a TPCAP folder loads through load_scenario_dir, sorted, non-CSV files skipped",
          "[tpcap]") {
  if (test::dataset_files(test::Dataset::Tpcap).empty()) return;
  const std::vector<Scenario> all = load_scenario_dir(test::tpcap_dir());  // README.md, LICENSE
  REQUIRE(all.size() == 20);
  CHECK(all.front().name == "Case1");
  CHECK(all[1].name == "Case10");                    // file-name order, as for ParkBench
  const Scenario one = load_scenario(case_file(7));  // dispatch on the extension
  CHECK(one.name == "Case7");
  CHECK(one.target.x == 0.0);
}

TEST_CASE("TPCAP trap: one CRLF row, read to its last value", "[tpcap]") {
  const Scenario crlf = parse_tpcap(kSquare);
  std::string lf = kSquare;
  lf.erase(lf.size() - 2, 1);  // "\r\n" -> "\n"
  std::string bare = kSquare.substr(0, kSquare.size() - 2);
  std::string column = bare;  // the "N-row-one-column" form of the official page
  for (char& c : column)
    if (c == ',') c = '\n';
  for (const std::string& text : {lf, bare, column, column + "\r\n"}) {
    const Scenario s = parse_tpcap(text);
    REQUIRE(s.obstacles.size() == 1);
    CHECK(s.obstacles[0].nodes.size() == crlf.obstacles[0].nodes.size());
    CHECK(s.obstacles[0].nodes[3].y == crlf.obstacles[0].nodes[3].y);
  }
  // The last value (y of the last vertex) is 1, not "1\r" or a parse failure.
  REQUIRE(crlf.obstacles[0].nodes.size() == 5);
  CHECK(crlf.obstacles[0].nodes[3].y == 1.0);
}

TEST_CASE("TPCAP trap: the published cases really are one CRLF row", "[tpcap]") {
  if (test::dataset_files(test::Dataset::Tpcap).empty()) return;
  const std::string text = io::read_file(case_file(1));
  REQUIRE(text.size() > 2);
  CHECK(text.substr(text.size() - 2) == "\r\n");
  CHECK(std::count(text.begin(), text.end(), '\n') == 1);
}

TEST_CASE("TPCAP trap: polygons are closed implicitly", "[tpcap]") {
  LoaderConfig config;
  config.clear_target_footprint = false;
  const Scenario s = parse_tpcap(kSquare, config);
  REQUIRE(s.obstacles.size() == 1);
  const auto& nodes = s.obstacles[0].nodes;
  REQUIRE(nodes.size() == 5);
  CHECK(nodes.back().x == nodes.front().x);
  CHECK(nodes.back().y == nodes.front().y);
  // Points along the closing edge (4,1) -> (4,-1), which the file does not list: x = 4 - 10.
  std::size_t on_closing_edge = 0;
  for (const Point2& p : s.obstacle_points)
    if (std::abs(p.x - (4.0 - 10.0)) < 1e-12 && std::abs(p.y) < 0.95) ++on_closing_edge;
  CHECK(on_closing_edge >= 18);  // 2 m at 0.1 m spacing
  // A file that repeats the first vertex is not closed twice.
  const Scenario repeated = parse_tpcap("0,0,0,10,0,0,1,5,4,-1,6,-1,6,1,4,1,4,-1", config);
  CHECK(repeated.obstacles[0].nodes.size() == 5);
}

TEST_CASE("TPCAP trap: headings are wrapped, the raw case keeps them", "[tpcap]") {
  const Scenario s = parse_tpcap("0,0,-5.121,10,0,-6.117,1,4,4,-1,6,-1,6,1,4,1");
  CHECK(s.start.heading_rad == Approx(-5.121 + 2 * kPi));
  CHECK(s.target.heading_rad == Approx(-6.117 + 2 * kPi));
  const io::TpcapCase raw =
      io::parse_tpcap_case("0,0,-5.121,10,0,-6.117,1,4,4,-1,6,-1,6,1,4,1", "mem.csv");
  CHECK(raw.start.heading_rad == -5.121);
}

TEST_CASE("TPCAP trap: the published cases' headings beyond pi are wrapped", "[tpcap]") {
  if (test::dataset_files(test::Dataset::Tpcap).empty()) return;
  // README: case 10 thetaf = -6.117, case 12 theta0 = -5.121, case 20 -4.098.
  const io::TpcapCase c10 = io::parse_tpcap_case(io::read_file(case_file(10)), "c10");
  CHECK(c10.goal.heading_rad == Approx(-6.117).margin(1e-3));
  CHECK(load_scenario(case_file(10)).target.heading_rad == Approx(c10.goal.heading_rad + 2 * kPi));
  CHECK(load_scenario(case_file(12)).start.heading_rad == Approx(-5.121 + 2 * kPi).margin(1e-3));
  CHECK(load_scenario(case_file(20)).start.heading_rad == Approx(-4.098 + 2 * kPi).margin(1e-3));
}

TEST_CASE("TPCAP trap: cases 13-15, 1e9 m from the origin, keep their precision", "[tpcap]") {
  // Synthetic: a 0.123456 m detail at 8.7e9 m survives (a float would round it to 1024 m).
  const std::string far =
      "8712345678.5,-354286007.25,0,8712345688.5,-354286007.25,0,1,3,"
      "8712345683.5,-354286009.25,8712345683.623456,-354286009.25,8712345683.5,-354286008.25";
  const Scenario s = parse_tpcap(far);
  CHECK(s.start.x == -10.0);
  REQUIRE(s.obstacles.size() == 1);
  CHECK(s.obstacles[0].nodes[1].x - s.obstacles[0].nodes[0].x == Approx(0.123456).margin(1e-5));
}

TEST_CASE("TPCAP trap: the published cases 13-15 keep their precision", "[tpcap]") {
  if (test::dataset_files(test::Dataset::Tpcap).empty()) return;
  for (int k = 13; k <= 15; ++k) {
    INFO("Case" << k);
    const io::TpcapCase raw = io::parse_tpcap_case(io::read_file(case_file(k)), "c");
    CHECK(std::hypot(raw.goal.x, raw.goal.y) > 4e9);
    const Scenario local = load_scenario(case_file(k), tpcap_car());
    const Point2 origin = io::tpcap_origin(raw);
    CHECK(local.start.x == raw.start.x - origin.x);  // exact: one subtraction in double
    CHECK(local.start.y == raw.start.y - origin.y);
    double extent = 0.0;
    for (std::size_t i = 0; i < raw.polygons.size(); ++i)
      for (std::size_t j = 0; j < raw.polygons[i].size(); ++j) {
        const Point2& p = local.obstacles[i].nodes[j];
        CHECK(p.x == raw.polygons[i][j].x - origin.x);
        CHECK(p.y == raw.polygons[i][j].y - origin.y);
        extent = std::max({extent, std::abs(p.x), std::abs(p.y)});
      }
    CHECK(extent < 100.0);  // a small local scene, as every downstream float or grid needs
    CHECK(std::hypot(local.start.x, local.start.y) ==
          Approx(kCases[k - 1].distance_m).margin(0.05));
  }
}

TEST_CASE("TPCAP trap: the 353-vertex case 19 and the redundant obstacles of cases 4-6",
          "[tpcap]") {
  if (test::dataset_files(test::Dataset::Tpcap).empty()) return;
  const Scenario s = load_scenario(case_file(19), tpcap_car());
  REQUIRE(s.obstacles.size() == 37);
  std::size_t nodes = 0;
  for (const Polyline& line : s.obstacles) nodes += line.nodes.size();
  // Every polygon closed once: 36 by the loader, and obstacle 32 (6 vertices), whose file
  // repeats its first vertex at the end, by the file itself.
  CHECK(nodes == 353 + 36);
  CHECK(s.obstacles[32].nodes.size() == 6);
  CHECK(s.obstacle_points.size() > 353);
  for (const int k : {4, 5, 6})
    CHECK(load_scenario(case_file(k), tpcap_car()).obstacles.size() == kCases[k - 1].obstacles);
}

TEST_CASE("bad TPCAP rows name the file and the value", "[tpcap][errors]") {
  using Catch::Contains;
  auto bad = [](const std::string& text) { return io::parse_tpcap(text, "bad.csv"); };
  REQUIRE_THROWS_WITH(bad(""), Contains("bad.csv: truncated row: 0 value(s)"));
  REQUIRE_THROWS_WITH(bad("1,2,3\r\n"), Contains("bad.csv: truncated row: 3 value(s)"));
  REQUIRE_THROWS_WITH(bad("0,0,zero,10,0,0,1,4,4,-1,6,-1,6,1,4,1"),
                      Contains("v[2] (theta0 (start heading)): 'zero' is not a number"));
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,1,4,4,-1,6,-1,6,x1,4,1"),
                      Contains("v[13] (obstacle 0, vertex 2, y): 'x1' is not a number"));
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,1,4,4,-1,6,-1,6,nan,4,1"),
                      Contains("v[13] (obstacle 0, vertex 2, y): 'nan' is not a finite number"));
  REQUIRE_THROWS_WITH(bad("0,0,0,inf,0,0,1,4,4,-1,6,-1,6,1,4,1"),
                      Contains("v[3] (xf (goal x)): 'inf' is not a finite number"));
  REQUIRE_THROWS_WITH(bad("0,0,0,1e999,0,0,1,4,4,-1,6,-1,6,1,4,1"),
                      Contains("'1e999' is not a finite number"));
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,1,4,4,,6,-1,6,1,4,1"),
                      Contains("v[9] (obstacle 0, vertex 0, y): empty value"));
  // Vertex counts that do not match the row.
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,1,4,4,-1,6,-1,6,1,4"),
                      Contains("bad.csv: truncated row: 15 values, but the vertex counts v[7..7] "
                               "ask for 16"));
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,1,4,4,-1,6,-1,6,1,4,1,7"),
                      Contains("bad.csv: row too long: 17 values"));
  REQUIRE_THROWS_WITH(
      bad("0,0,0,10,0,0,2,4,4,-1,6,-1,6,1,4,1"),
      Contains("truncated row: 16 values, but the vertex counts v[7..8] ask for 25"));
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,1,0"),
                      Contains("v[7] (vertex count of obstacle 0): empty polygon (0 vertices)"));
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,1,2,4,-1,6,-1"),
                      Contains("v[7] (vertex count of obstacle 0): 2 is out of range (a polygon "
                               "needs at least 3 vertices)"));
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,1,3.5,4,-1,6,-1,6,1"),
                      Contains("v[7] (vertex count of obstacle 0): 3.5 is not an integer"));
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,0"),
                      Contains("v[6] (m (obstacle count)): 0 is out of range"));
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,-2,4"), Contains("v[6] (m (obstacle count)): -2"));
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,9,4,4,-1"),
                      Contains("truncated row: 10 values, but m = 9 obstacles need 16"));
  // A point 1e9 m from the goal in an otherwise local case is corrupt.
  REQUIRE_THROWS_WITH(bad("0,0,0,10,0,0,1,3,4,-1,6,-1,1e9,1"),
                      Contains("bad.csv: obstacle 0, vertex 2 lies"));
}

TEST_CASE("a bad TPCAP file through load_scenario names the file", "[tpcap][errors]") {
  const fs::path dir = fs::temp_directory_path() / "parkbench_test_tpcap_bad";
  fs::create_directories(dir);
  const fs::path file = dir / "Broken.csv";
  io::write_file_atomically(file, "0,0,0,10,0,0,1,4,4,-1,6");
  REQUIRE_THROWS_WITH(load_scenario(file), Catch::Contains(file.string() + ": truncated row"));
  REQUIRE_THROWS_WITH(load_scenario_dir(dir), Catch::Contains("Broken.csv: truncated row"));
  REQUIRE_THROWS_WITH(io::load_tpcap(dir / "Missing.csv"),
                      Catch::Contains("Missing.csv: no such TPCAP file"));
  fs::remove_all(dir);
}
