// parkbench_render: draws a scenario (and optionally a path and an attention map) as SVG.
//
//   parkbench_render SCENARIO.json [--path PATH.json] [--weights W.json] [--footprints-every M]
//                    [--title T] [--top-k K] -o OUT.svg
//
// PATH.json: {"path": [{"x":..,"y":..,"heading":..,"steer":..,"direction":..}, ...]}
// W.json:    {"weights": [w0, w1, ...]}  aligned with the scenario's interpolated obstacle points,
//            or {"points": [[x, y, w], ...]}.
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/io/path_io.hpp"
#include "parkbench/render/svg_renderer.hpp"
#include "parkbench/io/scenario_io.hpp"

namespace {

using namespace parkbench;
using nlohmann::json;

constexpr const char* kUsage =
    "usage: parkbench_render SCENARIO.json [--path PATH.json] [--weights W.json]\n"
    "                        [--footprints-every M] [--title T] [--top-k K] [--verbose] -o OUT.svg\n";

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
                  " values, but the scenario has " + std::to_string(scenario.obstacle_points.size()) +
                  " obstacle points");
    for (std::size_t i = 0; i < weights.size(); ++i)
      out.push_back({scenario.obstacle_points[i],
                     finite_number(weights[i], file + ": weights[" + std::to_string(i) + "]")});
  } else if (document.is_object() && document.contains("points")) {
    const json& points = document["points"];
    if (!points.is_array()) throw Error(file + ": points: expected an array");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string where = file + ": points[" + std::to_string(i) + "]";
      if (!points[i].is_array() || points[i].size() != 3) throw Error(where + ": expected [x, y, w]");
      out.push_back({{finite_number(points[i][0], where + "[0]"), finite_number(points[i][1], where + "[1]")},
                     finite_number(points[i][2], where + "[2]")});
    }
  } else {
    throw Error(file + ": expected an object with key 'weights' or 'points'");
  }
  return out;
}

int render_main(int argc, char** argv) {
  const cli::Args args(argc, argv, {"path", "weights", "footprints-every", "title", "top-k", "out"},
                       {"verbose"});
  if (args.help()) {
    std::cout << kUsage;
    return 0;
  }
  cli::setup_logging(args.has("verbose"));
  if (args.positional().size() != 1) throw Error("expected exactly one SCENARIO.json\n" + std::string(kUsage));
  const auto out = args.get("out");
  if (!out) throw Error("missing -o OUT.svg\n" + std::string(kUsage));

  const Scenario scenario = load_scenario(args.positional()[0]);
  render::SvgOptions options;
  options.title = args.get_or("title", "");
  if (const auto path = args.get("path")) options.path = io::load_path(*path);
  if (const auto weights = args.get("weights")) options.weights = load_weights(*weights, scenario);
  options.footprints_every_m = args.get_double("footprints-every", 0.0);
  if (options.footprints_every_m < 0.0) throw Error("option --footprints-every must be >= 0");
  const long top_k = args.get_int("top-k", options.top_k);
  if (top_k < 0 || top_k > 100000) throw Error("option --top-k = " + std::to_string(top_k) + ": must be in [0, 100000]");
  options.top_k = static_cast<int>(top_k);

  render::save_svg(render::scenario_svg(scenario, options), *out);
  std::cout << "wrote " << *out << " (" << scenario.obstacles.size() << " polylines, "
            << scenario.obstacle_points.size() << " points, " << options.path.size()
            << " path points)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return parkbench::cli::run_main(render_main, argc, argv); }
