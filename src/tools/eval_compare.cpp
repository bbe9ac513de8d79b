#include "eval_compare.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "parkbench/core/error.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/render/line_plot.hpp"

namespace parkbench::cli {

void declare_compare_flags(CLI::App& app, CompareFlags& f) {
  app.add_option("--budget-plot", f.budget_plot,
                 "SVG of the cases solved against the time budget, a line per planner\n"
                 "(--planner a,b,c; Planner Arena's success vs time)")
      ->type_name("FILE");
  app.add_option("--paths-dir", f.paths_dir,
                 "one path file per case (CASE.json, parkbench_render --path reads it)")
      ->type_name("DIR");
  app.add_flag("--print-config", f.print_config,
               "print the planner's effective config (--config, --preset, --set,\n"
               "--policy, --vehicle and the defaults: every field) as JSON and exit");
}

std::string success_by_time_svg(const std::vector<Compared>& runs, double budget_s,
                                const std::string& title) {
  render::LinePlot plot;
  plot.title = title;
  plot.x_label = "time budget, log10 [s]";
  plot.y_label = "cases solved [%]";
  plot.y_min = 0.0;
  plot.y_max = 100.0;
  const double lo = -4.0, hi = std::log10(std::max(budget_s, 1e-3));
  constexpr int kSteps = 120;
  for (int i = 0; i <= kSteps; ++i) plot.x.push_back(lo + (hi - lo) * i / kSteps);
  for (const Compared& run : runs) {
    std::vector<double> times;
    for (const auto& c : run.report.cases)
      if (c.metrics.success) times.push_back(c.metrics.time_s);
    std::sort(times.begin(), times.end());
    const double n = static_cast<double>(std::max<std::size_t>(run.report.cases.size(), 1));
    render::LineSeries series;
    series.name = run.planner;
    for (const double x : plot.x) {
      const double t = std::pow(10.0, x);
      const auto solved = std::upper_bound(times.begin(), times.end(), t) - times.begin();
      series.y.push_back(100.0 * static_cast<double>(solved) / n);
    }
    plot.series.push_back(std::move(series));
  }
  return render::line_plot_svg(plot);
}

std::vector<std::string> planner_list(const std::string& text) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  std::string name;
  std::istringstream in(text);
  while (std::getline(in, name, ',')) {
    if (name.empty()) throw Error("--planner '" + text + "': an empty planner name");
    if (!has_planner(name)) {
      std::string known;
      for (const auto& e : planner_entries()) known += (known.empty() ? "" : ",") + e.name;
      throw Error("--planner: " + name + " not in {" + known + "}");
    }
    if (!seen.insert(name).second) throw Error("--planner: " + name + " is named twice");
    names.push_back(name);
  }
  return names;
}

}  // namespace parkbench::cli
