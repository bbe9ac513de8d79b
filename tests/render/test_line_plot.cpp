// Line plot SVG: ticks, legend, markers, gaps, errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "parkbench/core/error.hpp"
#include "parkbench/render/line_plot.hpp"
#include "svg_check.hpp"

using namespace parkbench;

TEST_CASE("nice ticks cover the range in 1-2-5 steps", "[line_plot]") {
  const auto ticks = render::nice_ticks(0.0, 1.0, 5);
  REQUIRE(ticks.size() == 6);
  CHECK(ticks[1] == Approx(0.2));
  const auto big = render::nice_ticks(0.0, 3.2e6, 8);  // raw step 4e5 rounds up to 5e5
  CHECK(big[1] - big[0] == Approx(5e5));
  CHECK(render::nice_ticks(1.0, 1.0).size() == 1);
}

TEST_CASE("a learning-curve plot has series, legend and stage markers", "[line_plot]") {
  render::LinePlot plot;
  plot.title = "learning curve";
  plot.x_label = "env steps";
  plot.y_label = "success rate";
  for (int i = 0; i < 50; ++i) plot.x.push_back(1e4 * i);
  render::LineSeries success{"success", {}, "", false}, ret{"return", {}, "#123456", true};
  for (int i = 0; i < 50; ++i) {
    success.y.push_back(i / 49.0);
    ret.y.push_back(i == 20 ? std::numeric_limits<double>::quiet_NaN() : std::sin(i * 0.1));
  }
  plot.series = {success, ret};
  plot.markers = {{1.5e5, "stage 2"}, {3.5e5, "stage 3"}};
  const std::string svg = render::line_plot_svg(plot);
  CHECK(test::svg_problem(svg).empty());
  CHECK(test::count(svg, "class=\"series\"") == 3);  // the NaN splits "return" in two
  CHECK(test::count(svg, "class=\"marker\"") == 2);
  CHECK(svg.find("stage 3") != std::string::npos);
  CHECK(svg.find(">success</text>") != std::string::npos);
  CHECK(svg.find("#123456") != std::string::npos);
  CHECK(svg.find(">env steps</text>") != std::string::npos);
  CHECK(test::count(svg, "class=\"tick\"") >= 8);
  CHECK(render::line_plot_svg(plot) == svg);
}

TEST_CASE("a series of the wrong length is an error", "[line_plot][errors]") {
  render::LinePlot plot;
  plot.x = {0.0, 1.0, 2.0};
  plot.series = {{"short", {1.0, 2.0}, "", false}};
  REQUIRE_THROWS_WITH(render::line_plot_svg(plot),
                      Catch::Contains("series 'short': 2 values for 3 x values"));
  plot.series.clear();
  CHECK(test::svg_problem(render::line_plot_svg(plot)).empty());  // empty plot still valid
}
