// parkbench_curve: learning curves from parkbench_train's progress.csv files (success rate over
// the last episodes against env steps), several runs in one picture, the first run's curriculum
// stage changes marked. Reads the whole CSV, so the curve covers every resume of a run.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/render/line_plot.hpp"

namespace parkbench {
namespace {

constexpr const char* kUsage = R"(usage: parkbench_curve PROGRESS.csv[=LABEL] [...] [--x steps|updates] [--title T]
                       [--y-label T] [--column NAME] [--y-min Y --y-max Y]
                       [--reference Y=LABEL] -o OUT.svg

Plots the success rate (window of parkbench_train's success column) of each run against env
steps (or PPO updates); the first run's stage promotions are marked. Any CSV with an
"update" (or "env_steps") and a "success_rate" column works, e.g. the logged_starts.csv of
scripts/watch_checkpoints.sh; "stage" and "promoted" columns are optional.

--column NAME   plot that column instead of success_rate (rows where it is empty are skipped,
                e.g. eval_mean_return of parkbench_train --env); the y range is then automatic
                unless --y-min/--y-max give it
--reference Y=LABEL  a dashed horizontal line at Y (a published result, say)
)";

struct Run {
  std::string label;
  std::vector<double> x, success;
  std::vector<render::VerticalMarker> markers;
};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();  // a trailing empty field
  return cells;
}

Run read_run(const std::string& spec, bool by_updates, const std::string& y_column) {
  const auto eq = spec.find('=');
  const std::string file = spec.substr(0, eq);
  Run run;
  run.label = eq == std::string::npos ? file : spec.substr(eq + 1);
  std::ifstream in(file);
  if (!in) throw Error(file + ": cannot open for reading");
  std::string line;
  if (!std::getline(in, line)) throw Error(file + ": empty file");
  const std::vector<std::string> header = split_csv_line(line);
  auto find = [&](const char* name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    return std::string::npos;
  };
  auto column = [&](const char* name) {
    const std::size_t i = find(name);
    if (i == std::string::npos)
      throw Error(file + ": no column '" + std::string(name) + "' in the header");
    return i;
  };
  const std::size_t c_x = column(by_updates ? "update" : "env_steps"),
                    c_success = column(y_column.c_str());
  const std::size_t c_stage = find("stage"), c_promoted = find("promoted");
  const bool has_stages = c_stage != std::string::npos && c_promoted != std::string::npos;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != header.size())
      throw Error(file + ": line " + std::to_string(number) + " has " +
                  std::to_string(cells.size()) + " fields, the header " +
                  std::to_string(header.size()));
    const std::string where = file + ": line " + std::to_string(number);
    if (cells[c_success].empty()) continue;  // e.g. no evaluation at this update
    const double x = cli::parse_double(where + " x", cells[c_x]);
    run.x.push_back(x);
    run.success.push_back(cli::parse_double(where + " " + y_column, cells[c_success]));
    if (has_stages && cells[c_promoted] == "1")
      run.markers.push_back({x, "stage " + cells[c_stage]});
  }
  if (run.x.empty()) throw Error(file + ": no data rows");
  return run;
}

int curve_main(int argc, char** argv) {
  const cli::Args args(argc, argv,
                       {"x", "title", "out", "y-label", "column", "y-min", "y-max", "reference"},
                       {"verbose"});
  if (args.help()) {
    std::cout << kUsage;
    return 0;
  }
  if (args.positional().empty()) throw Error("expected at least one PROGRESS.csv\n" + std::string(kUsage));
  const auto out = args.get("out");
  if (!out) throw Error("missing -o OUT.svg\n" + std::string(kUsage));
  const std::string x_axis = args.get_or("x", "steps");
  if (x_axis != "steps" && x_axis != "updates") throw Error("option --x: steps or updates");

  std::vector<Run> runs;
  const std::string y_column = args.get_or("column", "success_rate");
  for (const std::string& spec : args.positional())
    runs.push_back(read_run(spec, x_axis == "updates", y_column));
  // One shared x axis: 400 even steps up to the longest run; each run is interpolated linearly
  // on it (NaN past its own end), which keeps the SVG small for runs of many thousand updates.
  double x_max = 0.0;
  for (const Run& r : runs) x_max = std::max(x_max, r.x.back());
  constexpr int kSamples = 400;
  std::vector<double> xs;
  for (int i = 0; i <= kSamples; ++i) xs.push_back(x_max * i / kSamples);
  render::LinePlot plot;
  plot.title = args.get_or("title", "learning curve");
  plot.x_label = x_axis == "updates" ? "PPO updates" : "env steps (primitive)";
  plot.y_label = args.get_or("y-label", y_column == "success_rate" ? "training success rate" : y_column);
  plot.x = xs;
  if (y_column == "success_rate") {
    plot.y_min = 0.0;
    plot.y_max = 1.0;
  }
  if (args.has("y-min") || args.has("y-max")) {
    plot.y_min = args.get_double("y-min", 0.0);
    plot.y_max = args.get_double("y-max", 1.0);
    if (!(plot.y_min < plot.y_max)) throw Error("options --y-min/--y-max: need y-min < y-max");
  }
  plot.markers = runs.front().markers;
  for (const Run& r : runs) {
    render::LineSeries s;
    s.name = r.label;
    s.y.assign(xs.size(), std::nan(""));
    std::size_t j = 0;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      if (xs[k] < r.x.front() || xs[k] > r.x.back()) continue;
      while (j + 1 < r.x.size() && r.x[j + 1] < xs[k]) ++j;
      const std::size_t n = std::min(j + 1, r.x.size() - 1);
      const double span = r.x[n] - r.x[j];
      const double t = span > 0.0 ? std::clamp((xs[k] - r.x[j]) / span, 0.0, 1.0) : 0.0;
      s.y[k] = r.success[j] + t * (r.success[n] - r.success[j]);
    }
    plot.series.push_back(std::move(s));
  }
  if (const auto reference = args.get("reference")) {
    const auto eq = reference->find('=');
    render::LineSeries line;
    line.name = eq == std::string::npos ? "reference" : reference->substr(eq + 1);
    line.y.assign(xs.size(), cli::parse_double("option --reference", reference->substr(0, eq)));
    line.colour = "#000000";
    line.dashed = true;
    plot.series.push_back(std::move(line));
  }
  io::write_file_atomically(*out, render::line_plot_svg(plot));
  std::cout << "wrote " << *out << " (" << runs.size() << " run(s), " << xs.size() << " x values)\n";
  return 0;
}

}  // namespace
}  // namespace parkbench

int main(int argc, char** argv) { return parkbench::cli::run_main(parkbench::curve_main, argc, argv); }
