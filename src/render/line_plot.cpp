#include "parkbench/render/line_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "parkbench/core/error.hpp"
#include "parkbench/render/svg_writer.hpp"

namespace parkbench::render {
namespace {

using detail::num;

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                    "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string tick_label(double value, double step) {
  char buffer[32];
  // Env-step axes run into millions: 500k, 1.5M read better than 5e+05, 1.5e+06.
  if (step >= 1000.0) {
    const bool mega = step >= 1e5 && std::abs(value) >= 1e6 - 0.5 * step;
    const double scaled = value / (mega ? 1e6 : 1e3);
    std::snprintf(buffer, sizeof buffer, "%g%s", scaled, value == 0.0 ? "" : mega ? "M" : "k");
  } else {
    const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    std::snprintf(buffer, sizeof buffer, "%.*f", std::min(decimals, 6), value);
  }
  std::string text = buffer;
  if (text == "-0") text = "0";
  return text;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade;
  for (const double f : {1.0, 2.0, 5.0, 10.0})
    if (f * decade >= raw) {
      step = f * decade;
      break;
    }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}

std::string line_plot_svg(const LinePlot& plot) {
  for (const LineSeries& s : plot.series)
    if (s.y.size() != plot.x.size())
      throw Error("line plot series '" + s.name + "': " + std::to_string(s.y.size()) +
                  " values for " + std::to_string(plot.x.size()) + " x values");
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (double x : plot.x)
    if (std::isfinite(x)) x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
  for (const VerticalMarker& m : plot.markers)
    if (std::isfinite(m.x)) x_lo = std::min(x_lo, m.x), x_hi = std::max(x_hi, m.x);
  for (const LineSeries& s : plot.series)
    for (double y : s.y)
      if (std::isfinite(y)) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  if (plot.y_min < plot.y_max) y_lo = plot.y_min, y_hi = plot.y_max;
  if (!(x_lo <= x_hi)) x_lo = 0.0, x_hi = 1.0;
  if (!(y_lo <= y_hi)) y_lo = 0.0, y_hi = 1.0;
  if (x_lo == x_hi) x_lo -= 0.5, x_hi += 0.5;
  if (y_lo == y_hi) y_lo -= 0.5, y_hi += 0.5;
  if (!(plot.y_min < plot.y_max)) {  // a little headroom on automatic ranges
    const double pad = 0.05 * (y_hi - y_lo);
    y_lo -= pad, y_hi += pad;
  }

  const double left = 70.0, right = 20.0, top = plot.title.empty() ? 20.0 : 40.0, bottom = 55.0;
  const double w = plot.width_px - left - right, h = plot.height_px - top - bottom;
  auto px = [&](double x) { return left + (x - x_lo) / (x_hi - x_lo) * w; };
  auto py = [&](double y) { return top + (y_hi - y) / (y_hi - y_lo) * h; };

  detail::SvgWriter svg(plot.width_px, plot.height_px);
  const auto x_ticks = nice_ticks(x_lo, x_hi), y_ticks = nice_ticks(y_lo, y_hi);
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
  svg.add("<g class=\"grid\" stroke=\"#dddddd\" stroke-width=\"1\">");
  for (double t : x_ticks)
    svg.add("<line x1=\"" + num(px(t)) + "\" y1=\"" + num(top) + "\" x2=\"" + num(px(t)) +
            "\" y2=\"" + num(top + h) + "\"/>");
  for (double t : y_ticks)
    svg.add("<line x1=\"" + num(left) + "\" y1=\"" + num(py(t)) + "\" x2=\"" + num(left + w) +
            "\" y2=\"" + num(py(t)) + "\"/>");
  svg.add("</g>");
  svg.add("<rect class=\"axes\" x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(w) +
          "\" height=\"" + num(h) + "\" fill=\"none\" stroke=\"black\"/>");
  for (double t : x_ticks)
    svg.text(px(t), top + h + 18.0, tick_label(t, x_step),
             "class=\"tick\" font-size=\"12\" text-anchor=\"middle\"");
  for (double t : y_ticks)
    svg.text(left - 6.0, py(t) + 4.0, tick_label(t, y_step),
             "class=\"tick\" font-size=\"12\" text-anchor=\"end\"");
  if (!plot.x_label.empty())
    svg.text(left + w / 2.0, plot.height_px - 12.0, plot.x_label,
             "font-size=\"14\" text-anchor=\"middle\"");
  if (!plot.y_label.empty())
    svg.text(16.0, top + h / 2.0, plot.y_label,
             "font-size=\"14\" text-anchor=\"middle\" transform=\"rotate(-90 16 " +
                 num(top + h / 2.0) + ")\"");
  if (!plot.title.empty())
    svg.text(plot.width_px / 2.0, 24.0, plot.title,
             "class=\"title\" font-size=\"16\" text-anchor=\"middle\"");

  std::size_t marker_index = 0;
  for (const VerticalMarker& m : plot.markers) {
    if (!std::isfinite(m.x)) continue;
    // Labels step down in three rows, so that close markers do not print over each other.
    const double label_y = top + 12.0 + 13.0 * static_cast<double>(marker_index++ % 3);
    svg.add("<line class=\"marker\" x1=\"" + num(px(m.x)) + "\" y1=\"" + num(top) + "\" x2=\"" +
            num(px(m.x)) + "\" y2=\"" + num(top + h) +
            "\" stroke=\"#555555\" stroke-dasharray=\"4,3\"/>");
    svg.text(px(m.x) + 3.0, label_y, m.label,
             "class=\"marker-label\" font-size=\"11\" fill=\"#555555\"");
  }
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const LineSeries& s = plot.series[k];
    const std::string colour = s.colour.empty() ? kPalette[k % 8] : s.colour;
    // NaN splits the series into separate polylines.
    std::string points;
    std::size_t run = 0;  // points in the current run
    auto flush = [&] {
      if (run == 1) {  // an isolated value (NaN on both sides) shows as a dot
        const std::size_t comma = points.find(',');
        svg.add("<circle class=\"series\" cx=\"" + points.substr(0, comma) + "\" cy=\"" +
                points.substr(comma + 1) + "\" r=\"3\" fill=\"" + detail::escape_xml(colour) +
                "\"/>");
      } else if (run > 1)
        svg.add("<polyline class=\"series\" points=\"" + points + "\" fill=\"none\" stroke=\"" +
                detail::escape_xml(colour) + "\" stroke-width=\"2\"" +
                (s.dashed ? " stroke-dasharray=\"6,4\"" : "") + "/>");
      points.clear();
      run = 0;
    };
    for (std::size_t i = 0; i < plot.x.size(); ++i) {
      if (!std::isfinite(s.y[i]) || !std::isfinite(plot.x[i])) {
        flush();
        continue;
      }
      const double y = std::clamp(s.y[i], y_lo, y_hi);
      points += (points.empty() ? "" : " ") + num(px(plot.x[i])) + "," + num(py(y));
      ++run;
    }
    flush();
  }
  const double legend_h = 18.0 * static_cast<double>(plot.series.size()) + 4.0;
  std::size_t longest = 0;
  for (const LineSeries& s : plot.series) longest = std::max(longest, s.name.size());
  const double legend_w =
      std::max(152.0, 40.0 + 7.0 * static_cast<double>(longest));  // ~7 px a glyph at 12 px
  // Top right, below the marker labels.
  const double legend_top = top + (plot.markers.empty() ? 2.0 : 44.0);
  if (!plot.series.empty())
    svg.add("<rect class=\"legend-box\" x=\"" + num(left + w - legend_w - 4.0) + "\" y=\"" +
            num(legend_top) + "\" width=\"" + num(legend_w) + "\" height=\"" + num(legend_h) +
            "\" fill=\"white\" fill-opacity=\"0.85\"/>");
  // Legend last, inside the axes, so that no line crosses it.
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const LineSeries& s = plot.series[k];
    const std::string colour = s.colour.empty() ? kPalette[k % 8] : s.colour;
    const double ly = legend_top + 12.0 + 18.0 * static_cast<double>(k),
                 lx = left + w - legend_w + 2.0;
    svg.add("<line class=\"legend\" x1=\"" + num(lx) + "\" y1=\"" + num(ly - 4.0) + "\" x2=\"" +
            num(lx + 24.0) + "\" y2=\"" + num(ly - 4.0) + "\" stroke=\"" +
            detail::escape_xml(colour) + "\" stroke-width=\"2\"" +
            (s.dashed ? " stroke-dasharray=\"6,4\"" : "") + "/>");
    svg.text(lx + 30.0, ly, s.name, "class=\"legend\" font-size=\"12\"");
  }
  return svg.finish();
}

}  // namespace parkbench::render
