// parkbench_curve: learning curves from parkbench_train's progress.csv files (success rate over
// the last episodes against env steps), several runs in one picture, the first run's curriculum
// stage changes marked. Reads the whole CSV, so the curve covers every resume of a run.
#include <algorithm>
#include <cmath>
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

constexpr const char* kUsage =
    R"(usage: parkbench_curve PROGRESS.csv[=LABEL] [...] [--x steps|updates] [--title T]
                       [--y-label T] [--column NAME] [--y-min Y --y-max Y]
                       [--reference Y=LABEL] -o OUT.svg

Plots the success rate (window of parkbench_train's success column) of each run against env
steps (or PPO updates); the first run's stage promotions are marked. Any CSV with an
"update" (or "env_steps") and a "success_rate" column works, e.g. the logged_starts.csv of
parkbench_eval --watch; "stage" and "promoted" columns are optional.
)";

//! The largest CSV read [bytes]: a progress.csv of 10^5 updates is ~30 MB; a device or a
//! mistaken multi-GB file is cut off here instead of filling memory.
constexpr std::size_t kMaxCsvBytes = std::size_t{64} << 20;

struct Run {
  std::string label;
  std::vector<double> x, success;
  std::vector<render::VerticalMarker> markers;
};

//! One line without its ending: CRLF (RFC 4180's own ending, Python's csv module's default)
//! reads as LF.
bool read_line(std::istream& in, std::string& line) {
  if (!std::getline(in, line)) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();  // a trailing empty field
  return cells;
}

std::string cli_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

Run read_run(const std::string& spec, bool by_updates, const std::string& y_column) {
  const auto eq = spec.find('=');
  const std::string file = spec.substr(0, eq);
  Run run;
  run.label = eq == std::string::npos ? file : spec.substr(eq + 1);
  std::istringstream in(io::read_file(file, kMaxCsvBytes));
  std::string line;
  if (!read_line(in, line)) throw Error(file + ": empty file");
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
  while (read_line(in, line)) {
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
    // The plot interpolates along x: a row that goes back would draw nothing (runs are logged
    // in order, a resume cuts the log back first).
    if (!run.x.empty() && x < run.x.back())
      throw Error(where + ": " + header[c_x] + " " + cells[c_x] + " is below the previous row's " +
                  cli_number(run.x.back()) + " (rows must be in increasing order)");
    run.x.push_back(x);
    run.success.push_back(cli::parse_double(where + " " + y_column, cells[c_success]));
    if (has_stages && cells[c_promoted] == "1")
      run.markers.push_back({x, "stage " + cells[c_stage]});
  }
  if (run.x.empty()) throw Error(file + ": no data rows");
  return run;
}

//! "Y=LABEL" or "Y", Y a finite number.
const CLI::Validator kReference(
    [](std::string& text) -> std::string {
      try {
        (void)cli::parse_double("Y", text.substr(0, text.find('=')));
      } catch (const Error&) {
        return "'" + text + "': expected Y=LABEL with Y a finite number";
      }
      return "";
    },
    "");

int curve_main(int argc, char** argv) {
  CLI::App app;
  cli::init_app(app, kUsage);
  std::vector<std::string> specs;
  std::optional<std::string> out, title, y_label, reference;
  std::string x_axis = "steps", y_column = "success_rate";
  std::optional<double> y_min, y_max;
  bool verbose = false;
  app.add_option("PROGRESS.csv[=LABEL]", specs, "the runs' CSV files, each optionally labelled")
      ->required()
      ->type_name("")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--x", x_axis, "the x axis: env steps (default) or PPO updates")
      ->type_name("steps|updates")
      ->check(CLI::IsMember({"steps", "updates"}).description(""));
  app.add_option("--title", title, "picture title (default \"learning curve\")")->type_name("T");
  app.add_option("--y-label", y_label, "the y axis' label")->type_name("T");
  app.add_option("--column", y_column,
                 "plot that column instead of success_rate (rows where it is empty are\n"
                 "skipped, e.g. eval_mean_return of parkbench_ppo_check); the y range\n"
                 "is then automatic unless --y-min/--y-max give it")
      ->type_name("NAME");
  app.add_option("--y-min", y_min, "the y range's low end (with --y-max)")
      ->type_name("Y")
      ->transform(cli::FiniteNumber);
  app.add_option("--y-max", y_max, "the y range's high end (with --y-min)")
      ->type_name("Y")
      ->transform(cli::FiniteNumber);
  app.add_option("--reference", reference,
                 "a dashed horizontal line at Y (a published result, say)")
      ->type_name("Y=LABEL")
      ->check(kReference);
  cli::add_out(app, out, "OUT.svg", "the SVG to write")->required();
  cli::add_verbose(app, verbose);
  if (!cli::parse(app, argc, argv)) return 0;
  std::vector<cli::PathFlag> inputs;
  for (const std::string& spec : specs)
    inputs.push_back({"PROGRESS.csv", spec.substr(0, spec.find('='))});
  cli::check_outputs({{"-o/--out", *out}}, inputs);
  cli::prepare_outputs({{"-o/--out", *out}});

  std::vector<Run> runs;
  for (const std::string& spec : specs)
    runs.push_back(read_run(spec, x_axis == "updates", y_column));
  // One shared x axis: 400 even steps up to the longest run; each run is interpolated linearly
  // on it (NaN past its own end), which keeps the SVG small for runs of many thousand updates.
  double x_max = 0.0;
  for (const Run& r : runs) x_max = std::max(x_max, r.x.back());
  constexpr int kSamples = 400;
  std::vector<double> xs;
  for (int i = 0; i <= kSamples; ++i) xs.push_back(x_max * i / kSamples);
  render::LinePlot plot;
  plot.title = title.value_or("learning curve");
  plot.x_label = x_axis == "updates" ? "PPO updates" : "env steps (primitive)";
  plot.y_label = y_label.value_or(y_column == "success_rate" ? "training success rate" : y_column);
  plot.x = xs;
  if (y_column == "success_rate") {
    plot.y_min = 0.0;
    plot.y_max = 1.0;
  }
  if (y_min || y_max) {
    plot.y_min = y_min.value_or(0.0);
    plot.y_max = y_max.value_or(1.0);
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
  if (reference) {
    const auto eq = reference->find('=');
    render::LineSeries line;
    line.name = eq == std::string::npos ? "reference" : reference->substr(eq + 1);
    line.y.assign(xs.size(), cli::parse_double("option --reference", reference->substr(0, eq)));
    line.colour = "#000000";
    line.dashed = true;
    plot.series.push_back(std::move(line));
  }
  io::write_file_atomically(*out, render::line_plot_svg(plot));
  std::cout << "wrote " << *out << " (" << runs.size() << " run(s), " << xs.size()
            << " x values)\n";
  return 0;
}

}  // namespace
}  // namespace parkbench

int main(int argc, char** argv) {
  return parkbench::cli::run_main(parkbench::curve_main, argc, argv);
}
