// 01_load_and_render: load the bundled parking scenarios, print a summary of each, and draw one
// of them (obstacles red, start magenta, target cyan, as in the paper's figures) to an SVG file
// in the temp folder.
//
//   example_01_load_and_render [SCENARIO_DIR]
//
// SCENARIO_DIR defaults to the bundled scenarios/ folder of the source tree.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "parkbench/io/scenario_io.hpp"
#include "parkbench/render/svg_renderer.hpp"

int main(int argc, char** argv) {
  try {
    const std::filesystem::path dir = argc > 1 ? argv[1] : PARKBENCH_EXAMPLE_SCENARIO_DIR;
    // Points every 0.1 m along the obstacle contours, the target footprint cleared (defaults).
    const std::vector<parkbench::Scenario> scenarios = parkbench::load_scenario_dir(dir);
    std::printf("%zu scenarios in %s\n", scenarios.size(), dir.string().c_str());
    for (const parkbench::Scenario& s : scenarios) {
      const double distance = std::hypot(s.target.x - s.start.x, s.target.y - s.start.y);
      const double turn_deg = parkbench::rad_to_deg(
          std::abs(parkbench::angle_diff(s.target.heading_rad, s.start.heading_rad)));
      std::printf("  %-22s %3zu polylines %5zu points  start->target %5.1f m  turn %5.1f deg\n",
                  s.name.c_str(), s.obstacles.size(), s.obstacle_points.size(), distance, turn_deg);
    }
    parkbench::render::SvgOptions options;
    options.title = scenarios.front().name;
    const auto out = std::filesystem::temp_directory_path() / "parkbench_example_01.svg";
    parkbench::render::save_svg(parkbench::render::scenario_svg(scenarios.front(), options), out);
    std::printf("drew %s to %s\n", scenarios.front().name.c_str(), out.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
