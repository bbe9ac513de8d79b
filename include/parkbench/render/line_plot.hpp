#pragma once
// A small SVG line-plot writer: named series over a shared x axis, ticks, legend, and labelled
// vertical markers (learning curves with curriculum stage changes marked).
#include <string>
#include <vector>

namespace parkbench::render {

struct LineSeries {
  std::string name;       //!< legend entry
  std::vector<double> y;  //!< one value per x; NaN leaves a gap
  std::string colour;     //!< CSS colour; empty = next of the default palette
  bool dashed{false};
};

struct VerticalMarker {
  double x{0.0};      //!< position on the x axis
  std::string label;  //!< e.g. "stage 2"
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<double> x;  //!< shared x values, increasing
  std::vector<LineSeries> series;
  std::vector<VerticalMarker> markers;
  double y_min{0.0}, y_max{0.0};  //!< fixed y range when y_min < y_max, else automatic
  double width_px{800.0};
  double height_px{450.0};
};

//! The plot as SVG text (deterministic). Throws parkbench::Error when a series' length differs
//! from x's.
std::string line_plot_svg(const LinePlot& plot);

//! "Nice" tick positions (1, 2, 5 x 10^k steps) covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace parkbench::render
