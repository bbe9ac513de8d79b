#include "parkbench/trajectory/trajectory_plots.hpp"

#include <vector>

#include "parkbench/render/line_plot.hpp"

namespace parkbench::trajectory {

namespace {

render::LinePlot time_plot(const Trajectory& trajectory, const std::string& title,
                           const std::string& y_label) {
  render::LinePlot plot;
  plot.title = title;
  plot.x_label = "time (s)";
  plot.y_label = y_label;
  // x must increase: a sample that repeats the previous time (a zero-length stop) is left out.
  for (const TrajectoryPoint& p : trajectory.points)
    if (plot.x.empty() || p.t_s > plot.x.back()) plot.x.push_back(p.t_s);
  for (std::size_t k = 1; k < trajectory.segments.size(); ++k)
    plot.markers.push_back({trajectory.segments[k].start_s,
                            trajectory.segments[k].path.direction > 0 ? "forward" : "reverse"});
  return plot;
}

render::LineSeries series(const Trajectory& trajectory, const std::string& name,
                          double (*value)(const TrajectoryPoint&)) {
  render::LineSeries s;
  s.name = name;
  double last_t = 0.0;
  for (const TrajectoryPoint& p : trajectory.points) {
    if (!s.y.empty() && !(p.t_s > last_t)) continue;
    s.y.push_back(value(p));
    last_t = p.t_s;
  }
  return s;
}

//! A quantity of the trajectory over time: its name and how to read it from a point.
struct Quantity {
  std::string name;
  double (*value)(const TrajectoryPoint&);
};

//! The SVG of `solid` and, dashed, `dashed` (its derivative or its control) against time.
std::string two_series_plot(const Trajectory& trajectory, const std::string& title,
                            const std::string& y_label, const Quantity& solid,
                            const Quantity& dashed) {
  render::LinePlot plot = time_plot(trajectory, title, y_label);
  plot.series.push_back(series(trajectory, solid.name, solid.value));
  plot.series.push_back(series(trajectory, dashed.name, dashed.value));
  plot.series.back().dashed = true;
  return render::line_plot_svg(plot);
}

}  // namespace

std::string speed_plot_svg(const Trajectory& trajectory, const std::string& title) {
  return two_series_plot(trajectory, title.empty() ? "speed" : title, "m/s, m/s^2",
                         {"v (m/s)", [](const TrajectoryPoint& p) { return p.v_mps; }},
                         {"a (m/s^2)", [](const TrajectoryPoint& p) { return p.a_mps2; }});
}

std::string curvature_plot_svg(const Trajectory& trajectory, const std::string& title) {
  return two_series_plot(trajectory, title.empty() ? "curvature" : title, "1/m, rad",
                         {"curvature (1/m)", [](const TrajectoryPoint& p) { return p.curvature; }},
                         {"steering (rad)", [](const TrajectoryPoint& p) { return p.steer_rad; }});
}

}  // namespace parkbench::trajectory
