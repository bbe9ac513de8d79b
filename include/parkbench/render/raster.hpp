#pragma once
// The scenario picture of svg_renderer.hpp as pixels, for Gymnasium's render_mode "rgb_array":
// the same view and colours (without the title and the scale bar's text), drawn by a small
// software rasteriser, so that no image library is needed.
#include <cstdint>
#include <vector>

#include "parkbench/render/svg_renderer.hpp"

namespace parkbench::render {

//! An RGB picture: row-major, three bytes (R, G, B) a pixel, row 0 at the top.
struct RgbImage {
  int width{0};
  int height{0};
  std::vector<std::uint8_t> pixels;  //!< width * height * 3 bytes
  const std::uint8_t* at(int x, int y) const {
    return pixels.data() + 3 * (static_cast<std::size_t>(y) * width + x);
  }
};

//! What scenario_svg(scenario, options) draws (obstacles, expanded nodes, footprints along the
//! path, target, start, path; not the title, the scale bar or the attention weights) on white,
//! the longer side options.max_size_px pixels. Deterministic. Throws parkbench::Error unless
//! max_size_px is in [16, 4096].
RgbImage scenario_rgb(const Scenario& scenario, const SvgOptions& options = {});

}  // namespace parkbench::render
