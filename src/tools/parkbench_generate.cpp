// parkbench_generate: procedural parking scenes in the ParkBench JSON format.
//
//   parkbench_generate --family rear_in|head_in|parallel|angled [--level L] --n N --seed S
//                      --out DIR [--threads T] [--config FILE] [--no-check] [--mirror]
//   parkbench_generate --print-config                      (the built-in config as JSON)
//   parkbench_generate --measure DIR [--measure-against DIR2] [--plot OUT.svg] [--table OUT.md]
//
// Seeds: training [0, 1000000), validation [1000000, 2000000), test [2000000, 3000000)
// (docs/generator.md). Each scene is written atomically as
// DIR/<family>_<level>_<seed>_<index>.json.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/generator/scene_generator.hpp"
#include "parkbench/generator/scene_stats.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/mpi/job.hpp"
#include "parkbench/mpi/rank_checks.hpp"
#include "parkbench/render/line_plot.hpp"

namespace {

using namespace parkbench;
using namespace parkbench::generator;

constexpr const char* kUsage =
    "usage: parkbench_generate --family rear_in|head_in|parallel|angled [--level L] --n N\n"
    "                          --seed S --out DIR [--threads T] [--config FILE] [--no-check]\n"
    "                          [--mirror]\n"
    "       parkbench_generate --print-config\n"
    "       parkbench_generate --measure DIR [--measure-against DIR2] [--plot OUT.svg]\n"
    "                          [--table OUT.md]\n"
    "seeds: training [0, 1000000), validation [1000000, 2000000), test [2000000, 3000000)\n";

//! The command line, parsed.
struct Flags {
  std::optional<std::string> family, level, out, config, measure, measure_against, plot, table;
  std::optional<int> n, threads;
  std::optional<std::uint64_t> seed;
  bool no_check{false}, mirror{false}, print_config{false}, verbose{false};
};

void declare(CLI::App& app, Flags& f) {
  std::vector<std::string> families;
  for (const Family family : {Family::RearIn, Family::HeadIn, Family::Parallel, Family::Angled})
    families.push_back(to_string(family));
  app.add_option("--family", f.family, "the scene family")
      ->type_name("rear_in|head_in|parallel|angled")
      ->check(CLI::IsMember(families).description(""));
  app.add_option("--level", f.level, "the family's difficulty level (default: its default level)")
      ->type_name("L");
  app.add_option("--n", f.n, "how many scenes, in [1, 1000000]")
      ->type_name("N")
      ->transform(cli::Integer)
      ->check(cli::in_range(1, kMaxSetScenes));
  cli::add_seed(app, f.seed,
                "the set's seed: training [0, 1000000), validation [1000000, 2000000),\n"
                "test [2000000, 3000000)");
  cli::add_out(app, f.out, "DIR", "the folder the scenes are written to");
  cli::add_threads(app, f.threads, "threads generating and checking scenes (default 1)");
  cli::add_config(app, f.config, "the generator config (default: the built-in one)");
  app.add_flag("--no-check", f.no_check, "skip the solvability check of each scene");
  app.add_flag("--mirror", f.mirror,
               "write the mirrored scenes (left and right swapped, named ..._mirror)");
  app.add_flag("--print-config", f.print_config, "print the generator config as JSON and exit");
  app.add_option("--measure", f.measure, "measure the scenes of DIR and print a table")
      ->type_name("DIR");
  app.add_option("--measure-against", f.measure_against, "with --measure: a second set beside it")
      ->type_name("DIR2");
  app.add_option("--plot", f.plot, "with --measure: the quantile plots as SVG")
      ->type_name("OUT.svg");
  app.add_option("--table", f.table, "with --measure: the table as Markdown")->type_name("OUT.md");
  cli::add_verbose(app, f.verbose);
}

// ---- --measure --------------------------------------------------------------------------------

struct Measured {
  std::string label;
  std::vector<SceneStats> stats;
};

Measured measure_dir(const std::string& dir) {
  Measured m;
  m.label = std::filesystem::path(dir).lexically_normal().filename().string();
  if (m.label.empty()) m.label = dir;
  for (const Scenario& s : load_scenario_dir(dir)) m.stats.push_back(measure_scene(s));
  return m;
}

std::vector<double> field_values(const Measured& m, std::size_t field) {
  std::vector<double> v;
  for (const SceneStats& s : m.stats)
    if (const double x = scene_stat(s, field); std::isfinite(x)) v.push_back(x);
  std::sort(v.begin(), v.end());
  return v;
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(sorted.size() - 1, lo + 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

std::string measure_table(const std::vector<Measured>& sets) {
  std::ostringstream out;
  out << "| measure | set | scenes measured | min | q25 | median | q75 | max |\n"
      << "|---|---|---|---|---|---|---|---|\n";
  const auto& names = scene_stat_names();
  for (std::size_t f = 0; f < names.size(); ++f) {
    for (const Measured& m : sets) {
      const std::vector<double> v = field_values(m, f);
      const int d = names[f] == "points" || names[f] == "obstacles" ? 0 : 2;
      out << "| " << names[f] << " | " << m.label << " | " << v.size() << "/" << m.stats.size()
          << " | " << fixed(quantile(v, 0.0), d) << " | " << fixed(quantile(v, 0.25), d) << " | "
          << fixed(quantile(v, 0.5), d) << " | " << fixed(quantile(v, 0.75), d) << " | "
          << fixed(quantile(v, 1.0), d) << " |\n";
    }
  }
  return out.str();
}

//! One panel per measure: each set's quantile function (value over the fraction of scenes), side
//! by side; panels are nested SVGs on a grid.
std::string measure_plot(const std::vector<Measured>& sets) {
  const auto& names = scene_stat_names();
  const int columns = 2;
  const double w = 520.0, h = 300.0;
  const int rows = static_cast<int>((names.size() + columns - 1) / columns);
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << columns * w << "\" height=\""
      << rows * h << "\" viewBox=\"0 0 " << columns * w << " " << rows * h << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const int samples = 101;
  for (std::size_t f = 0; f < names.size(); ++f) {
    render::LinePlot plot;
    plot.title = names[f] + " (quantiles over scenes)";
    plot.x_label = "fraction of scenes";
    plot.y_label = names[f];
    plot.width_px = w;
    plot.height_px = h;
    for (int i = 0; i < samples; ++i) plot.x.push_back(static_cast<double>(i) / (samples - 1));
    for (std::size_t k = 0; k < sets.size(); ++k) {
      const std::vector<double> v = field_values(sets[k], f);
      render::LineSeries series;
      series.name = sets[k].label + " (" + std::to_string(v.size()) + ")";
      series.dashed = k > 0;
      for (const double x : plot.x) series.y.push_back(quantile(v, x));
      plot.series.push_back(std::move(series));
    }
    std::string panel = render::line_plot_svg(plot);
    if (const auto p = panel.find("<svg"); p != std::string::npos) panel = panel.substr(p);
    const double x0 = static_cast<double>(f % columns) * w;
    const double y0 = static_cast<double>(f / columns) * h;
    // Place the panel by giving the nested <svg> an x/y.
    panel.insert(4, " x=\"" + fixed(x0, 0) + "\" y=\"" + fixed(y0, 0) + "\"");
    out << panel << "\n";
  }
  out << "</svg>\n";
  return out.str();
}

int measure_main(const Flags& flags) {
  std::vector<cli::PathFlag> outputs, inputs{{"--measure", *flags.measure, true}};
  if (flags.measure_against) inputs.push_back({"--measure-against", *flags.measure_against, true});
  if (flags.table) outputs.push_back({"--table", *flags.table});
  if (flags.plot) outputs.push_back({"--plot", *flags.plot});
  cli::check_outputs(outputs, inputs);
  cli::prepare_outputs(outputs);
  std::vector<Measured> sets{measure_dir(*flags.measure)};
  if (flags.measure_against) sets.push_back(measure_dir(*flags.measure_against));
  const std::string table = measure_table(sets);
  std::cout << table;
  if (flags.table) io::write_file_atomically(*flags.table, table);
  if (flags.plot) io::write_file_atomically(*flags.plot, measure_plot(sets));
  return 0;
}

// ---- generation ---------------------------------------------------------------------------------

int body(int argc, char** argv) {
  CLI::App app;
  cli::init_app(app, kUsage);
  Flags flags;
  declare(app, flags);
  if (!cli::parse(app, argc, argv)) return 0;
  // Under mpirun the ranks share the solvability checks; rank 0 writes (docs/cluster.md).
  const mpi::Communicator& comm = mpi::job();
  mpi::require_same_run(comm, cli::command_line_text(argc, argv));
  cli::setup_logging(flags.verbose);
  if (flags.measure) return comm.is_root() ? measure_main(flags) : 0;
  if (flags.config && flags.out)  // before any work: the folder must not hold the config
    cli::check_outputs({{"--out", *flags.out, true}}, {{"--config", *flags.config}});
  const GeneratorConfig config =
      flags.config ? load_generator_config(*flags.config) : default_generator_config();
  if (flags.print_config) {
    if (!comm.is_root()) return 0;
    std::cout << generator_config_to_string(config);
    return 0;
  }
  // Required unless --measure or --print-config, so checked here rather than by the parser.
  for (const char* required : {"family", "n", "seed", "out"})
    if (app.count(std::string("--") + required) == 0)
      throw Error(std::string("option --") + required + " is required (see --help)");
  SetRequest request;
  request.family = family_from_string(*flags.family);
  request.level = flags.level.value_or("");
  request.seed = *flags.seed;
  try {
    validate_seed(request.seed);
  } catch (const Error& e) {
    throw Error("--seed: " + e.message());
  }
  request.n = *flags.n;                         // in [1, 1000000]
  request.threads = flags.threads.value_or(1);  // in [1, 256]
  request.check_solvable = !flags.no_check;
  request.mirror = flags.mirror;
  const std::filesystem::path out = *flags.out;
  (void)config.level(request.family, request.level);  // an unknown level fails before any work

  if (comm.is_root()) cli::prepare_outputs({{"--out", out.string(), true}});
  cli::Progress progress("generate", request.n, "scenes");
  // Each scene is written as soon as it is made (rank 0), so memory holds one batch of the set.
  std::size_t written = 0;
  const SetResult result = stream_set(
      config, request,
      [&](Scenario&& scene) {
        if (!comm.is_root()) return;
        cli::write_output({"--out", out.string(), true},
                          [&] { save_scenario(scene, out / (scene.name + ".json")); });
        progress.update(++written);
      },
      &comm);
  if (!comm.is_root()) return 0;
  progress.finish();
  const std::string level = config.level_name(request.family, request.level);
  std::cout << "wrote " << written << " scenes (" << to_string(request.family) << "/" << level
            << ", seed " << request.seed << ", " << seed_purpose(request.seed) << " range) to "
            << out.string() << "\n"
            << "candidates " << result.candidates << ", discarded " << result.discarded << " ("
            << fixed(100.0 * result.discarded / std::max(1, result.candidates), 1)
            << " %), generate " << fixed(result.generate_s, 3) << " s, check "
            << fixed(result.check_s, 3) << " s\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return parkbench::cli::run_main(body, argc, argv); }
