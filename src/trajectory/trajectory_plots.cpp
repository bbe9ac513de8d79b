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

}  // namespace

std::string speed_plot_svg(const Trajectory& trajectory, const std::string& title) {
  render::LinePlot plot = time_plot(trajectory, title.empty() ? "speed" : title, "m/s, m/s^2");
  plot.series.push_back(
      series(trajectory, "v (m/s)", [](const TrajectoryPoint& p) { return p.v_mps; }));
  plot.series.push_back(
      series(trajectory, "a (m/s^2)", [](const TrajectoryPoint& p) { return p.a_mps2; }));
  plot.series.back().dashed = true;
  return render::line_plot_svg(plot);
}

std::string curvature_plot_svg(const Trajectory& trajectory, const std::string& title) {
  render::LinePlot plot = time_plot(trajectory, title.empty() ? "curvature" : title, "1/m, rad");
  plot.series.push_back(
      series(trajectory, "curvature (1/m)", [](const TrajectoryPoint& p) { return p.curvature; }));
  plot.series.push_back(
      series(trajectory, "steering (rad)", [](const TrajectoryPoint& p) { return p.steer_rad; }));
  plot.series.back().dashed = true;
  return render::line_plot_svg(plot);
}

}  // namespace parkbench::trajectory
