#pragma once
// Module render in one include: SVG pictures and line plots.
#include "parkbench/render/line_plot.hpp"
#include "parkbench/render/raster.hpp"
#include "parkbench/render/svg_renderer.hpp"
#include "parkbench/render/svg_writer.hpp"
