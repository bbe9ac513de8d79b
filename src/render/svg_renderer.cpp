#include "parkbench/render/svg_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "parkbench/core/footprint.hpp"
#include "parkbench/render/svg_writer.hpp"

namespace parkbench::render {
namespace {

using detail::num;

// The paper's figure colours.
constexpr const char* kObstacle = "#e41a1c";
constexpr const char* kStart = "#ff00ff";
constexpr const char* kTarget = "#00cccc";
constexpr const char* kPath = "#1f4fd8";
constexpr const char* kGhost = "#999999";
constexpr const char* kExpanded = "#ff7f00";  // a search's expanded nodes

//! World metres to picture pixels, y flipped so that world +y is up.
struct View {
  double min_x{0.0}, max_y{0.0}, scale{1.0};
  double px(double x) const { return (x - min_x) * scale; }
  double py(double y) const { return (max_y - y) * scale; }
};

struct Box {
  double min_x{std::numeric_limits<double>::infinity()}, min_y{min_x};
  double max_x{-min_x}, max_y{-min_x};
  void add(const Point2& p) {
    if (!is_finite(p)) return;
    min_x = std::min(min_x, p.x);
    min_y = std::min(min_y, p.y);
    max_x = std::max(max_x, p.x);
    max_y = std::max(max_y, p.y);
  }
  bool empty() const { return !(min_x <= max_x); }
};

std::string points_attr(const View& v, const Point2* begin, const Point2* end) {
  std::string out;
  for (const Point2* p = begin; p != end; ++p) {
    if (!out.empty()) out += ' ';
    out += num(v.px(p->x)) + "," + num(v.py(p->y));
  }
  return out;
}

std::string footprint_polygon(const View& v, const Footprint& fp, const Pose& pose,
                              const std::string& attributes) {
  const auto vertices = fp.vertices_at(pose);
  return "<polygon points=\"" + points_attr(v, vertices.data(), vertices.data() + vertices.size()) +
         "\" " + attributes + "/>";
}

//! An arrow from the footprint's centre along the heading, as long as half the car.
std::string heading_arrow(const View& v, const Footprint& fp, const Pose& pose,
                          const std::string& colour) {
  const double half = 0.25 * fp.vehicle().length;
  const Point2 tail = to_world(pose, {fp.vehicle().center_offset() - half, 0.0});
  const Point2 tip = to_world(pose, {fp.vehicle().center_offset() + half, 0.0});
  const Point2 left = to_world(pose, {fp.vehicle().center_offset() + half - 0.5, 0.3});
  const Point2 right = to_world(pose, {fp.vehicle().center_offset() + half - 0.5, -0.3});
  const Point2 head[3] = {tip, left, right};
  return "<line x1=\"" + num(v.px(tail.x)) + "\" y1=\"" + num(v.py(tail.y)) + "\" x2=\"" +
         num(v.px(tip.x)) + "\" y2=\"" + num(v.py(tip.y)) + "\" stroke=\"" + colour +
         "\" stroke-width=\"2\"/>\n<polygon points=\"" + points_attr(v, head, head + 3) +
         "\" fill=\"" + colour + "\"/>";
}

//! A "nice" scale bar length (1, 2, 5 x 10^k m) of about a fifth of the picture width.
double scale_bar_length(double width_m) {
  const double target = width_m / 5.0;
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  for (const double f : {5.0, 2.0, 1.0})
    if (f * decade <= target) return f * decade;
  return decade;
}

std::string format_metres(double m) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, m >= 1.0 ? "%.0f m" : "%.1f m", m);
  return buffer;
}

//! White to dark red by weight fraction w in [0, 1].
std::string heat_colour(double w) {
  w = std::clamp(w, 0.0, 1.0);
  const int r = static_cast<int>(std::lround(255 - 75 * w));
  const int g = static_cast<int>(std::lround(220 * (1.0 - w)));
  const int b = static_cast<int>(std::lround(120 * (1.0 - w)));
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", r, g, b);
  return buffer;
}

void draw_path(detail::SvgWriter& svg, const View& view, const std::vector<PathPoint>& path) {
  // One polyline per run of equal direction; a run starts at the last point of the previous one
  // so that the drawn path has no gaps.
  std::size_t begin = 0;
  while (begin + 1 < path.size()) {
    const int direction = path[begin + 1].direction;
    std::size_t end = begin + 1;
    while (end + 1 < path.size() && path[end + 1].direction == direction) ++end;
    std::vector<Point2> run;
    for (std::size_t i = begin; i <= end; ++i) run.push_back({path[i].pose.x, path[i].pose.y});
    svg.add(std::string("<polyline class=\"path-") + (direction < 0 ? "reverse" : "forward") +
            "\" points=\"" + points_attr(view, run.data(), run.data() + run.size()) +
            "\" fill=\"none\" stroke=\"" + kPath + "\" stroke-width=\"2.5\"" +
            (direction < 0 ? " stroke-dasharray=\"8,5\"" : "") + "/>");
    begin = end;
  }
}

}  // namespace

std::string scenario_svg(const Scenario& scenario, const SvgOptions& options) {
  const Footprint fp(options.vehicle);
  Box box;
  for (const Pose& pose : {scenario.start, scenario.target})
    for (const Point2& p : fp.vertices_at(pose)) box.add(p);
  for (const PathPoint& p : options.path) box.add({p.pose.x, p.pose.y});
  for (const Polyline& line : scenario.obstacles)
    for (const Point2& p : line.nodes) box.add(p);
  for (const Point2& p : scenario.obstacle_points) box.add(p);
  for (const WeightedPoint& p : options.weights) box.add(p.point);
  for (const Point2& p : options.expanded) box.add(p);
  if (box.empty()) box.add({0.0, 0.0});

  const double margin = std::max(0.0, options.margin_m);
  const double width_m = box.max_x - box.min_x + 2.0 * margin;
  const double height_m = box.max_y - box.min_y + 2.0 * margin;
  const double title_px = options.title.empty() ? 0.0 : 30.0;
  View view;
  view.scale = options.max_size_px / std::max({width_m, height_m, 1.0});
  view.min_x = box.min_x - margin;
  view.max_y = box.max_y + margin + title_px / view.scale;
  detail::SvgWriter svg(width_m * view.scale, height_m * view.scale + title_px);
  const double point_r = std::max(1.2, 0.05 * view.scale);

  if (options.draw_polylines) {
    svg.add("<g class=\"obstacles\" fill=\"none\" stroke=\"" + std::string(kObstacle) +
            "\" stroke-width=\"1.5\" stroke-linecap=\"round\">");
    for (const Polyline& line : scenario.obstacles) {
      if (line.nodes.size() == 1)
        svg.add("<circle cx=\"" + num(view.px(line.nodes[0].x)) + "\" cy=\"" +
                num(view.py(line.nodes[0].y)) + "\" r=\"" + num(2.0 * point_r) + "\"/>");
      else if (line.nodes.size() > 1)
        svg.add("<polyline points=\"" +
                points_attr(view, line.nodes.data(), line.nodes.data() + line.nodes.size()) +
                "\"/>");
    }
    svg.add("</g>");
  }
  if (options.draw_points && options.weights.empty()) {
    svg.add("<g class=\"obstacle-points\" fill=\"" + std::string(kObstacle) + "\">");
    for (const Point2& p : scenario.obstacle_points)
      svg.add("<circle cx=\"" + num(view.px(p.x)) + "\" cy=\"" + num(view.py(p.y)) + "\" r=\"" +
              num(point_r) + "\"/>");
    svg.add("</g>");
  }
  if (!options.weights.empty()) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const WeightedPoint& p : options.weights)
      if (std::isfinite(p.weight)) lo = std::min(lo, p.weight), hi = std::max(hi, p.weight);
    const double span = hi > lo ? hi - lo : 1.0;
    // Draw light to heavy so that heavy points end up on top; ties keep their input order.
    std::vector<std::size_t> order(options.weights.size());
    std::iota(order.begin(), order.end(), 0);
    auto weight_of = [&](std::size_t i) {
      const double w = options.weights[i].weight;
      return std::isfinite(w) ? w : lo;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return weight_of(a) < weight_of(b); });
    const std::size_t top_k =
        std::min(order.size(), static_cast<std::size_t>(std::max(0, options.top_k)));
    svg.add("<g class=\"attention\">");
    for (std::size_t rank = 0; rank < order.size(); ++rank) {
      const WeightedPoint& p = options.weights[order[rank]];
      const double w = (weight_of(order[rank]) - lo) / span;
      const bool top = rank + top_k >= order.size();
      svg.add("<circle" + std::string(top ? " class=\"top-k\"" : "") + " cx=\"" +
              num(view.px(p.point.x)) + "\" cy=\"" + num(view.py(p.point.y)) + "\" r=\"" +
              num(point_r * (1.0 + 2.0 * w)) + "\" fill=\"" + heat_colour(w) + "\"" +
              (top ? " stroke=\"black\" stroke-width=\"1.5\"" : "") + "/>");
    }
    svg.add("</g>");
  }
  if (!options.expanded.empty()) {
    svg.add("<g class=\"expanded\" fill=\"" + std::string(kExpanded) + "\" fill-opacity=\"0.7\">");
    for (const Point2& p : options.expanded)
      svg.add("<circle cx=\"" + num(view.px(p.x)) + "\" cy=\"" + num(view.py(p.y)) + "\" r=\"" +
              num(2.0 * point_r) + "\"/>");
    svg.add("</g>");
  }
  if (options.footprints_every_m > 0.0 && !options.path.empty()) {
    svg.add("<g class=\"path-footprints\" fill=\"none\" stroke=\"" + std::string(kGhost) +
            "\" stroke-width=\"1\">");
    double since = options.footprints_every_m;  // the first pose gets one
    for (std::size_t i = 0; i < options.path.size(); ++i) {
      if (i > 0)
        since += std::hypot(options.path[i].pose.x - options.path[i - 1].pose.x,
                            options.path[i].pose.y - options.path[i - 1].pose.y);
      if (since + 1e-9 < options.footprints_every_m && i + 1 != options.path.size()) continue;
      svg.add(footprint_polygon(view, fp, options.path[i].pose, ""));
      since = 0.0;
    }
    svg.add("</g>");
  }
  svg.add(footprint_polygon(view, fp, scenario.target,
                            "class=\"target\" fill=\"" + std::string(kTarget) +
                                "\" fill-opacity=\"0.25\" stroke=\"" + kTarget +
                                "\" stroke-width=\"2\""));
  svg.add(heading_arrow(view, fp, scenario.target, kTarget));
  svg.add(footprint_polygon(view, fp, scenario.start,
                            "class=\"start\" fill=\"" + std::string(kStart) +
                                "\" fill-opacity=\"0.2\" stroke=\"" + kStart +
                                "\" stroke-width=\"2\""));
  svg.add(heading_arrow(view, fp, scenario.start, kStart));
  if (!options.path.empty()) {
    svg.add("<g class=\"path\">");
    draw_path(svg, view, options.path);
    svg.add("</g>");
  }

  // Scale bar, bottom left.
  const double bar_m = scale_bar_length(width_m);
  const double bar_x = 10.0, bar_y = height_m * view.scale + title_px - 12.0;
  svg.add("<g class=\"scale-bar\"><line x1=\"" + num(bar_x) + "\" y1=\"" + num(bar_y) + "\" x2=\"" +
          num(bar_x + bar_m * view.scale) + "\" y2=\"" + num(bar_y) +
          "\" stroke=\"black\" stroke-width=\"3\"/>");
  svg.text(bar_x, bar_y - 6.0, format_metres(bar_m), "font-size=\"13\"");
  svg.add("</g>");
  if (!options.title.empty())
    svg.text(width_m * view.scale / 2.0, 21.0, options.title,
             "class=\"title\" font-size=\"17\" text-anchor=\"middle\"");
  return svg.finish();
}

}  // namespace parkbench::render
