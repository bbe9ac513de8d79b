#include "parkbench/render/raster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>

#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"

namespace parkbench::render {
namespace {

using Rgb = std::array<std::uint8_t, 3>;
// The colours of svg_renderer.cpp.
constexpr Rgb kObstacle{0xe4, 0x1a, 0x1c};
constexpr Rgb kStart{0xff, 0x00, 0xff};
constexpr Rgb kTarget{0x00, 0xcc, 0xcc};
constexpr Rgb kPath{0x1f, 0x4f, 0xd8};
constexpr Rgb kGhost{0x99, 0x99, 0x99};
constexpr Rgb kExpanded{0xff, 0x7f, 0x00};

struct Canvas {
  RgbImage image;
  double min_x{0.0}, max_y{0.0}, scale{1.0};  // world metres to pixels, world +y up

  double px(double x) const { return (x - min_x) * scale; }
  double py(double y) const { return (max_y - y) * scale; }

  void blend(int x, int y, const Rgb& colour, double alpha) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
    std::uint8_t* p = image.pixels.data() + 3 * (static_cast<std::size_t>(y) * image.width + x);
    for (int c = 0; c < 3; ++c)
      p[c] = static_cast<std::uint8_t>(std::lround(p[c] + alpha * (colour[c] - p[c])));
  }
  //! A disc of radius r pixels around pixel coordinates (cx, cy).
  void disc(double cx, double cy, double r, const Rgb& colour, double alpha = 1.0) {
    const int x0 = static_cast<int>(std::floor(cx - r)), x1 = static_cast<int>(std::ceil(cx + r));
    const int y0 = static_cast<int>(std::floor(cy - r)), y1 = static_cast<int>(std::ceil(cy + r));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= std::max(r, 0.5)) blend(x, y, colour, alpha);
  }
  //! A world-space segment, `width` pixels wide: discs every half pixel along it.
  void line(const Point2& a, const Point2& b, double width, const Rgb& colour) {
    const double ax = px(a.x), ay = py(a.y), bx = px(b.x), by = py(b.y);
    const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * std::hypot(bx - ax, by - ay))));
    for (int i = 0; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      disc(ax + t * (bx - ax), ay + t * (by - ay), 0.5 * width, colour);
    }
  }
  //! Fills a world-space polygon (even-odd rule, one sample at each pixel centre).
  void fill(const std::vector<Point2>& polygon, const Rgb& colour, double alpha) {
    double top = std::numeric_limits<double>::infinity(), bottom = -top;
    for (const Point2& p : polygon)
      top = std::min(top, py(p.y)), bottom = std::max(bottom, py(p.y));
    const int y0 = std::max(0, static_cast<int>(std::floor(top)));
    const int y1 = std::min(image.height - 1, static_cast<int>(std::ceil(bottom)));
    std::vector<double> crossings;
    for (int y = y0; y <= y1; ++y) {
      const double cy = y + 0.5;
      crossings.clear();
      for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Point2& p = polygon[i];
        const Point2& q = polygon[(i + 1) % polygon.size()];
        const double pyy = py(p.y), qy = py(q.y);
        if ((pyy <= cy) != (qy <= cy))
          crossings.push_back(px(p.x) + (cy - pyy) / (qy - pyy) * (px(q.x) - px(p.x)));
      }
      std::sort(crossings.begin(), crossings.end());
      for (std::size_t k = 0; k + 1 < crossings.size(); k += 2)
        for (int x = static_cast<int>(std::ceil(crossings[k] - 0.5)); x + 0.5 <= crossings[k + 1];
             ++x)
          blend(x, y, colour, alpha);
    }
  }
  void outline(const std::vector<Point2>& polygon, double width, const Rgb& colour) {
    for (std::size_t i = 0; i < polygon.size(); ++i)
      line(polygon[i], polygon[(i + 1) % polygon.size()], width, colour);
  }
};

std::vector<Point2> footprint_at(const Footprint& fp, const Pose& pose) {
  const auto vertices = fp.vertices_at(pose);
  return {vertices.begin(), vertices.end()};
}

}  // namespace

RgbImage scenario_rgb(const Scenario& scenario, const SvgOptions& options) {
  if (!(options.max_size_px >= 16.0 && options.max_size_px <= 4096.0))
    throw Error(detail::field_message("SvgOptions", "max_size_px", options.max_size_px,
                                      "must be in [16, 4096] for a raster picture"));
  const Footprint fp(options.vehicle);
  // The extent of scenario_svg's picture (its title row aside).
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x, max_x = -min_x,
         max_y = -min_x;
  auto add = [&](const Point2& p) {
    if (!is_finite(p)) return;
    min_x = std::min(min_x, p.x), min_y = std::min(min_y, p.y);
    max_x = std::max(max_x, p.x), max_y = std::max(max_y, p.y);
  };
  for (const Pose& pose : {scenario.start, scenario.target})
    for (const Point2& p : fp.vertices_at(pose)) add(p);
  for (const PathPoint& p : options.path) add({p.pose.x, p.pose.y});
  for (const Polyline& line : scenario.obstacles)
    for (const Point2& p : line.nodes) add(p);
  for (const Point2& p : scenario.obstacle_points) add(p);
  for (const Point2& p : options.expanded) add(p);
  if (!(min_x <= max_x)) min_x = max_x = min_y = max_y = 0.0;

  const double margin = std::max(0.0, options.margin_m);
  const double width_m = max_x - min_x + 2.0 * margin, height_m = max_y - min_y + 2.0 * margin;
  Canvas canvas;
  canvas.scale = options.max_size_px / std::max({width_m, height_m, 1.0});
  canvas.min_x = min_x - margin;
  canvas.max_y = max_y + margin;
  canvas.image.width = std::max(1, static_cast<int>(std::lround(width_m * canvas.scale)));
  canvas.image.height = std::max(1, static_cast<int>(std::lround(height_m * canvas.scale)));
  canvas.image.pixels.assign(static_cast<std::size_t>(canvas.image.width) * canvas.image.height * 3,
                             255);
  const double point_r = std::max(1.2, 0.05 * canvas.scale);

  if (options.draw_polylines)
    for (const Polyline& line : scenario.obstacles) {
      if (line.nodes.size() == 1)
        canvas.disc(canvas.px(line.nodes[0].x), canvas.py(line.nodes[0].y), 2.0 * point_r,
                    kObstacle);
      for (std::size_t i = 1; i < line.nodes.size(); ++i)
        canvas.line(line.nodes[i - 1], line.nodes[i], 1.5, kObstacle);
    }
  if (options.draw_points)
    for (const Point2& p : scenario.obstacle_points)
      canvas.disc(canvas.px(p.x), canvas.py(p.y), point_r, kObstacle);
  for (const Point2& p : options.expanded)
    canvas.disc(canvas.px(p.x), canvas.py(p.y), 2.0 * point_r, kExpanded, 0.7);
  if (options.footprints_every_m > 0.0 && !options.path.empty()) {
    double since = options.footprints_every_m;  // the first pose gets one, as in the SVG
    for (std::size_t i = 0; i < options.path.size(); ++i) {
      if (i > 0)
        since += std::hypot(options.path[i].pose.x - options.path[i - 1].pose.x,
                            options.path[i].pose.y - options.path[i - 1].pose.y);
      if (since + 1e-9 < options.footprints_every_m && i + 1 != options.path.size()) continue;
      canvas.outline(footprint_at(fp, options.path[i].pose), 1.0, kGhost);
      since = 0.0;
    }
  }
  for (const auto& [pose, colour, alpha] :
       {std::tuple{scenario.target, kTarget, 0.25}, std::tuple{scenario.start, kStart, 0.2}}) {
    const std::vector<Point2> polygon = footprint_at(fp, pose);
    canvas.fill(polygon, colour, alpha);
    canvas.outline(polygon, 2.0, colour);
  }
  for (std::size_t i = 1; i < options.path.size(); ++i)
    canvas.line({options.path[i - 1].pose.x, options.path[i - 1].pose.y},
                {options.path[i].pose.x, options.path[i].pose.y}, 2.5, kPath);
  return std::move(canvas.image);
}

}  // namespace parkbench::render
