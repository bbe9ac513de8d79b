// The raster picture: the SVG's view and colours in pixels.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/error.hpp"
#include "parkbench/render/raster.hpp"

using namespace parkbench;

namespace {

Scenario raster_scene() {
  Scenario s;
  s.name = "raster";
  s.start = {-6.0, 3.0, 0.0};
  s.target = {0.0, -3.0, kPi / 2};
  s.obstacles = {{{{-10.0, -6.0}, {10.0, -6.0}}}};
  for (int i = 0; i <= 20; ++i) s.obstacle_points.push_back({-10.0 + i, -6.0});
  return s;
}

//! The pixel under world point (x, y), by the picture's own scale (the SVG's view).
const std::uint8_t* pixel(const render::RgbImage& image, double min_x, double max_y, double scale,
                          double x, double y) {
  return image.at(static_cast<int>((x - min_x) * scale), static_cast<int>((max_y - y) * scale));
}

}  // namespace

TEST_CASE("scenario_rgb: the SVG's view, its colours where the scene has them", "[render]") {
  const Scenario s = raster_scene();
  render::SvgOptions options;
  options.max_size_px = 400;
  options.margin_m = 2.0;
  for (int i = 0; i <= 30; ++i) options.path.push_back({{-6.0 + 0.2 * i, 3.0, 0.0}, 0.0, 1});
  const render::RgbImage image = render::scenario_rgb(s, options);
  // Extent: x from the wall's -10 to +10, y from the wall's -6 to the start footprint's top
  // (3 + half the 2 m width), 2 m of margin around: 24 m by 14 m, 400 / 24 px per metre.
  const double scale = 400.0 / 24.0;
  CHECK(image.width == 400);
  CHECK(image.height == static_cast<int>(std::lround(14.0 * scale)));
  REQUIRE(image.pixels.size() == static_cast<std::size_t>(image.width * image.height * 3));
  const double min_x = -12.0, max_y = 3.0 + 1.0 + 2.0;
  auto rgb = [&](double x, double y) { return pixel(image, min_x, max_y, scale, x, y); };
  const std::uint8_t* blank = rgb(8.0, 2.0);
  CHECK((blank[0] == 255 && blank[1] == 255 && blank[2] == 255));
  const std::uint8_t* wall = rgb(5.5, -6.0);  // the obstacle line: red
  CHECK((wall[0] == 0xe4 && wall[1] == 0x1a && wall[2] == 0x1c));
  const std::uint8_t* path = rgb(-3.0, 3.0);  // on the path: blue
  CHECK((path[0] == 0x1f && path[1] == 0x4f && path[2] == 0xd8));
  // Inside the target footprint, away from its outline: cyan at a quarter over white.
  const std::uint8_t* target = rgb(0.3, -1.5);
  CHECK(target[0] == std::lround(255 - 0.25 * 255));
  CHECK(target[1] == std::lround(255 - 0.25 * (255 - 0xcc)));
  CHECK(render::scenario_rgb(s, options).pixels == image.pixels);  // deterministic
}

TEST_CASE("scenario_rgb: expanded nodes in orange, a bad size refused", "[render]") {
  const Scenario s = raster_scene();
  render::SvgOptions options;
  options.max_size_px = 200;
  options.expanded = {{8.0, 1.0}};
  const render::RgbImage image = render::scenario_rgb(s, options);
  bool orange = false;
  for (std::size_t i = 0; i + 2 < image.pixels.size(); i += 3)
    orange = orange ||
             (image.pixels[i] == 255 && image.pixels[i + 1] < 200 && image.pixels[i + 2] < 120);
  CHECK(orange);
  options.max_size_px = 1e6;
  CHECK_THROWS_WITH(render::scenario_rgb(s, options), Catch::Contains("max_size_px"));
}
