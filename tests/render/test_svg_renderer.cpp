// Scenario SVG: well-formed, the expected elements and colours, deterministic.
#include <catch2/catch.hpp>
#include <filesystem>

#include "parkbench/io/atomic_file.hpp"
#include "parkbench/render/svg_renderer.hpp"
#include "svg_check.hpp"

using namespace parkbench;

namespace {
Scenario small_scene() {
  Scenario s;
  s.name = "small";
  s.start = {-6.0, 3.0, 0.0};
  s.target = {0.0, -3.9, kPi / 2};
  s.obstacles = {
      {{{-10.0, -5.4}, {10.0, -5.4}}}, {{{-1.8, -5.0}, {-1.8, 0.0}, {-3.6, 0.0}}}, {{{9.0, 9.0}}}};
  for (int i = 0; i <= 20; ++i) s.obstacle_points.push_back({-10.0 + i, -5.4});
  return s;
}
std::vector<PathPoint> small_path() {
  std::vector<PathPoint> path;
  for (int i = 0; i <= 40; ++i) path.push_back({{-6.0 + 0.2 * i, 3.0, 0.0}, 0.0, 1});
  for (int i = 1; i <= 30; ++i) path.push_back({{2.0 - 0.05 * i, 3.0 - 0.2 * i, kPi / 2}, 0.0, -1});
  return path;
}
}  // namespace

TEST_CASE("a scenario renders as well-formed SVG in the paper's colours", "[render]") {
  const std::string svg = render::scenario_svg(small_scene());
  INFO(svg.substr(0, 400));
  CHECK(test::svg_problem(svg).empty());
  CHECK(test::count(svg, "<polyline") == 2);  // two polylines; the 1-node one is a circle
  CHECK(test::count(svg, "<circle") == 21 + 1);
  CHECK(svg.find("#ff00ff") != std::string::npos);  // start magenta
  CHECK(svg.find("#00cccc") != std::string::npos);  // target cyan
  CHECK(svg.find("#e41a1c") != std::string::npos);  // obstacles red
  CHECK(svg.find("class=\"scale-bar\"") != std::string::npos);
  CHECK(svg.find("class=\"title\"") == std::string::npos);
  CHECK(svg.find("class=\"path") == std::string::npos);
}

TEST_CASE("paths, footprints, weights and titles appear as asked", "[render]") {
  render::SvgOptions options;
  options.title = "a <title> & more";
  options.path = small_path();
  options.footprints_every_m = 2.0;
  for (int i = 0; i < 21; ++i)
    options.weights.push_back({{-10.0 + i, -5.4}, i == 7 ? 10.0 : 0.1 * i});
  options.top_k = 3;
  const std::string svg = render::scenario_svg(small_scene(), options);
  CHECK(test::svg_problem(svg).empty());
  CHECK(svg.find("a &lt;title&gt; &amp; more") != std::string::npos);
  CHECK(test::count(svg, "class=\"path-forward\"") == 1);
  CHECK(test::count(svg, "class=\"path-reverse\"") == 1);
  CHECK(svg.find("stroke-dasharray") != std::string::npos);
  // 14.2 m of path, one footprint per 2 m from the first pose: 0, 2, .., 8, 10.1, 12.1, 14.2.
  const auto footprints = svg.substr(svg.find("path-footprints"));
  CHECK(test::count(footprints.substr(0, footprints.find("</g>")), "<polygon") == 8);
  CHECK(test::count(svg, "class=\"top-k\"") == 3);
  // The heaviest point is drawn last, i.e. on top, with a black ring.
  const std::size_t last_top = svg.rfind("class=\"top-k\"");
  CHECK(svg.find("cx=\"", last_top) != std::string::npos);
  CHECK(test::count(svg, "<circle") == 21 + 1);  // weighted points replace plain ones
}

TEST_CASE("a search's expanded nodes are orange dots, and widen the picture", "[render]") {
  render::SvgOptions options;
  options.expanded = {{-6.0, 3.0}, {-5.5, 3.2}, {30.0, 3.0}};  // the last lies far to the right
  const std::string plain = render::scenario_svg(small_scene());
  const std::string svg = render::scenario_svg(small_scene(), options);
  CHECK(test::svg_problem(svg).empty());
  const auto group = svg.substr(svg.find("class=\"expanded\""));
  CHECK(test::count(group.substr(0, group.find("</g>")), "<circle") == 3);
  CHECK(svg.find("#ff7f00") != std::string::npos);
  CHECK(plain.find("class=\"expanded\"") == std::string::npos);
  CHECK(svg.substr(0, 200) != plain.substr(0, 200));  // the width grew to hold x = 30
}

TEST_CASE("rendering is deterministic and saved atomically", "[render]") {
  render::SvgOptions options;
  options.path = small_path();
  const std::string a = render::scenario_svg(small_scene(), options);
  const std::string b = render::scenario_svg(small_scene(), options);
  CHECK(a == b);
  const auto file = std::filesystem::temp_directory_path() / "parkbench_test_render.svg";
  render::save_svg(a, file);
  CHECK(io::read_file(file) == a);
  std::filesystem::remove(file);
}

TEST_CASE("y points up and the view box holds every element", "[render]") {
  Scenario s = small_scene();
  const std::string svg = render::scenario_svg(s);
  // The target (y = -3.9) lies below the start (y = 3): larger picture y.
  auto first_number_after = [&](const std::string& key) {
    const std::size_t at = svg.find(key);
    REQUIRE(at != std::string::npos);
    const std::size_t points = svg.find("points=\"", at);
    const std::size_t comma = svg.find(',', points);
    return std::stod(svg.substr(comma + 1));
  };
  CHECK(first_number_after("class=\"target\"") > first_number_after("class=\"start\""));
  CHECK(svg.find("=\"-") == std::string::npos);  // nothing at negative picture coordinates
}
