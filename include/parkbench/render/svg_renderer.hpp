#pragma once
// Draws a scenario, and optionally a planned path and an attention map, as an SVG picture in the
// colours of the paper's figures: obstacles red, start footprint magenta, target footprint cyan,
// path blue (solid forward, dashed reverse). World y points up in the picture.
#include <filesystem>
#include <string>
#include <vector>

#include "parkbench/core/path_point.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/io/atomic_file.hpp"

namespace parkbench::render {

//! One obstacle point with a weight (e.g. an attention score); weights need not be normalised.
struct WeightedPoint {
  Point2 point{};
  double weight{0.0};
};

struct SvgOptions {
  std::string title;               //!< drawn at the top when not empty
  std::vector<PathPoint> path;     //!< drawn when not empty
  double footprints_every_m{0.0};  //!< grey footprints along the path every this far; 0 = none [m]
  //! Attention map: when not empty, these points are drawn coloured and sized by weight instead
  //! of the plain red obstacle points.
  std::vector<WeightedPoint> weights;
  //! Nodes a search expanded: drawn as orange dots under the path when not empty.
  std::vector<Point2> expanded;
  int top_k{8};                //!< the K heaviest weighted points get a black ring
  bool draw_points{true};      //!< the interpolated obstacle points
  bool draw_polylines{true};   //!< the obstacle polylines as given
  double margin_m{2.0};        //!< around everything drawn [m]
  double max_size_px{1000.0};  //!< the longer picture side [px]
  VehicleParams vehicle{};     //!< footprint shape
};

//! The picture as SVG text; deterministic (same input, same bytes).
std::string scenario_svg(const Scenario& scenario, const SvgOptions& options = {});

//! Writes an SVG text atomically (temp file + rename); throws parkbench::Error on failure.
inline void save_svg(const std::string& svg, const std::filesystem::path& file) {
  io::write_file_atomically(file, svg);
}

}  // namespace parkbench::render
