// parkbench_render: draws a scenario (and optionally a path and an attention map) as SVG.
//
//   parkbench_render SCENARIO.json [--path PATH.json] [--weights W.json] [--footprints-every M]
//                    [--title T] [--top-k K] -o OUT.svg
//
// PATH.json: {"path": [{"x":..,"y":..,"heading":..,"steer":..,"direction":..}, ...]}
// W.json:    {"weights": [w0, w1, ...]}  aligned with the scenario's interpolated obstacle points,
//            or {"points": [[x, y, w], ...]}.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/io/path_io.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/render/svg_renderer.hpp"

namespace {

using namespace parkbench;
using nlohmann::json;

constexpr const char* kUsage =
    "usage: parkbench_render SCENARIO.json [--path PATH.json] [--weights W.json]\n"
    "                        [--footprints-every M] [--title T] [--top-k K] [--verbose] -o "
    "OUT.svg\n";

double finite_number(const json& value, const std::string& where) {
  if (!value.is_number() || !std::isfinite(value.get<double>()))
    throw Error(where + ": expected a finite number, got " + value.dump());
  return value.get<double>();
}

std::vector<render::WeightedPoint> load_weights(const std::string& file, const Scenario& scenario) {
  const json document =
      parkbench::io::parse_json(parkbench::io::read_file(file, parkbench::io::kMaxJsonBytes), file);
  std::vector<render::WeightedPoint> out;
  if (document.is_object() && document.contains("weights")) {
    const json& weights = document["weights"];
    if (!weights.is_array()) throw Error(file + ": weights: expected an array");
    if (weights.size() != scenario.obstacle_points.size())
      throw Error(file + ": weights: " + std::to_string(weights.size()) +
                  " values, but the scenario has " +
                  std::to_string(scenario.obstacle_points.size()) + " obstacle points");
    for (std::size_t i = 0; i < weights.size(); ++i)
      out.push_back({scenario.obstacle_points[i],
                     finite_number(weights[i], file + ": weights[" + std::to_string(i) + "]")});
  } else if (document.is_object() && document.contains("points")) {
    const json& points = document["points"];
    if (!points.is_array()) throw Error(file + ": points: expected an array");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string where = file + ": points[" + std::to_string(i) + "]";
      if (!points[i].is_array() || points[i].size() != 3)
        throw Error(where + ": expected [x, y, w]");
      out.push_back(
          {{finite_number(points[i][0], where + "[0]"), finite_number(points[i][1], where + "[1]")},
           finite_number(points[i][2], where + "[2]")});
    }
  } else {
    throw Error(file + ": expected an object with key 'weights' or 'points'");
  }
  return out;
}

//! `svg` with a legend of its colours in the top right corner (the renderer's palette,
//! src/render/svg_renderer.cpp): obstacles, start, target and, when drawn, the path forward
//! and in reverse.
std::string with_legend(std::string svg, bool path) {
  const auto width_at = svg.find("viewBox=\"0 0 ");
  const auto end = svg.rfind("</svg>");
  if (width_at == std::string::npos || end == std::string::npos) return svg;
  const double width = std::strtod(svg.c_str() + width_at + 13, nullptr);
  struct Entry {
    const char *text, *colour, *style;
  };
  std::vector<Entry> entries{
      {"obstacles", "#e41a1c", ""}, {"start", "#ff00ff", ""}, {"target", "#00cccc", ""}};
  if (path) {
    entries.push_back({"path, forward", "#1f4fd8", ""});
    entries.push_back({"path, reverse", "#1f4fd8", " stroke-dasharray=\"8,5\""});
  }
  const double x = width - 150.0, line = 18.0;
  char text[512];
  std::string legend = "<g class=\"legend\" font-size=\"12\">\n";
  std::snprintf(text, sizeof text,
                "<rect x=\"%.2f\" y=\"6\" width=\"144\" height=\"%.2f\" fill=\"white\" "
                "fill-opacity=\"0.85\" stroke=\"#999\"/>\n",
                x, 8.0 + line * static_cast<double>(entries.size()));
  legend += text;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double y = 20.0 + line * static_cast<double>(i);
    std::snprintf(text, sizeof text,
                  "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" "
                  "stroke-width=\"2.5\"%s/><text x=\"%.2f\" y=\"%.2f\">%s</text>\n",
                  x + 8.0, y - 4.0, x + 38.0, y - 4.0, entries[i].colour, entries[i].style,
                  x + 46.0, y, entries[i].text);
    legend += text;
  }
  svg.insert(end, legend + "</g>\n");
  return svg;
}

int render_main(int argc, char** argv) {
  CLI::App app;
  cli::init_app(app, kUsage);
  std::string scenario_file;
  std::optional<std::string> out, path_file, weights_file, title;
  std::optional<double> footprints_every;
  std::optional<int> top_k;
  bool verbose = false;
  // No ExistingFile check: the loader's message says what was expected ("no such scenario file").
  app.add_option("SCENARIO.json", scenario_file, "the scenario to draw")->required()->type_name("");
  cli::add_input_file(app, "--path", path_file,
                      "a path to draw: {\"path\": [{\"x\":..,\"y\":..,\"heading\":..,\"steer\":..,"
                      "\n\"direction\":..}, ...]}",
                      "PATH.json");
  cli::add_input_file(app, "--weights", weights_file,
                      "an attention map: {\"weights\": [w0, w1, ...]} aligned with the\n"
                      "scenario's interpolated obstacle points, or {\"points\": [[x, y, w], ...]}",
                      "W.json");
  app.add_option("--footprints-every", footprints_every,
                 "draw the car's footprint every M m along the path (default 0: none)")
      ->type_name("M")
      ->transform(cli::FiniteNumber)
      ->check(cli::at_least(0.0));
  app.add_option("--title", title, "picture title (default: the scenario's name)")->type_name("T");
  bool no_legend = false;
  app.add_flag("--no-legend", no_legend, "leave out the legend of the colours");
  app.add_option("--top-k", top_k, "ring the K heaviest weighted points, in [0, 100000]")
      ->type_name("K")
      ->transform(cli::Integer)
      ->check(cli::in_range(0, 100000));
  cli::add_out(app, out, "OUT.svg", "the SVG to write")->required();
  cli::add_verbose(app, verbose);
  if (!cli::parse(app, argc, argv)) return 0;
  cli::setup_logging(verbose);
  std::vector<cli::PathFlag> inputs{{"SCENARIO.json", scenario_file}};
  if (path_file) inputs.push_back({"--path", *path_file});
  if (weights_file) inputs.push_back({"--weights", *weights_file});
  cli::check_outputs({{"-o/--out", *out}}, inputs);
  cli::prepare_outputs({{"-o/--out", *out}});

  const Scenario scenario = load_scenario(scenario_file);
  render::SvgOptions options;
  options.title = title.value_or(scenario.name);
  if (path_file) options.path = io::load_path(*path_file);
  if (weights_file) options.weights = load_weights(*weights_file, scenario);
  options.footprints_every_m = footprints_every.value_or(0.0);  // >= 0
  options.top_k = top_k.value_or(options.top_k);                // in [0, 100000]
  const std::string svg = render::scenario_svg(scenario, options);
  io::write_file_atomically(*out, no_legend ? svg : with_legend(svg, !options.path.empty()));
  std::cout << "wrote " << *out << " (" << scenario.obstacles.size() << " polylines, "
            << scenario.obstacle_points.size() << " points, " << options.path.size()
            << " path points)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return parkbench::cli::run_main(render_main, argc, argv); }
