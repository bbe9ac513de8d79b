// Path files: exact round trip and clear errors.
#include <catch2/catch.hpp>
#include <filesystem>

#include "parkbench/core/error.hpp"
#include "parkbench/io/path_io.hpp"

using namespace parkbench;

TEST_CASE("a path survives a save and a load exactly", "[path_io]") {
  std::vector<PathPoint> path;
  for (int i = 0; i < 50; ++i)
    path.push_back({{0.1 * i, 1.0 / 3.0 * i, 0.01 * i - 0.2}, 0.003 * i, i < 25 ? 1 : -1});
  const auto file = std::filesystem::temp_directory_path() / "parkbench_test_path.json";
  io::save_path(path, file);
  const auto back = io::load_path(file);
  REQUIRE(back.size() == path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    CHECK(back[i].pose.x == path[i].pose.x);
    CHECK(back[i].pose.y == path[i].pose.y);
    CHECK(back[i].pose.heading_rad == path[i].pose.heading_rad);
    CHECK(back[i].steer_rad == path[i].steer_rad);
    CHECK(back[i].direction == path[i].direction);
  }
  std::filesystem::remove(file);
}

TEST_CASE("optional keys default and bad paths are rejected", "[path_io][errors]") {
  const auto path = io::parse_path(R"({"path": [{"x": 1, "y": 2, "heading": 0.5}]})", "p.json");
  REQUIRE(path.size() == 1);
  CHECK(path[0].direction == 1);
  CHECK(path[0].steer_rad == 0.0);
  REQUIRE_THROWS_WITH(io::parse_path(R"({"path": [{"x": 1, "y": 2}]})", "p.json"),
                      Catch::Contains("p.json: path[0]: missing key 'heading'"));
  REQUIRE_THROWS_WITH(io::parse_path(R"({"path": [{"x": "a", "y": 2, "heading": 0}]})", "p.json"),
                      Catch::Contains("path[0]/x: expected a finite number, got \"a\""));
  REQUIRE_THROWS_WITH(
      io::parse_path(R"({"path": [{"x": 1, "y": 2, "heading": 0, "direction": 0}]})", "p.json"),
      Catch::Contains("direction: expected +1 or -1, got 0"));
  REQUIRE_THROWS_WITH(io::parse_path(R"({"points": []})", "p.json"), Catch::Contains("key 'path'"));
  REQUIRE_THROWS_WITH(io::parse_path(R"({"path": )", "p.json"), Catch::Contains("malformed JSON"));
  REQUIRE_THROWS_WITH(io::load_path("/nonexistent/p.json"), Catch::Contains("/nonexistent/p.json"));
}
