// parkbench_eval on a folder of scenarios (eval_modes.hpp): the folder run, and --watch, which
// scores a training run's checkpoints on the same cases.
#include <spdlog/spdlog.h>

#include <iostream>
#include <utility>

#include "cli_common.hpp"
#include "eval_modes.hpp"
#include "eval_watch.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/render/svg_renderer.hpp"
#include "parkbench/trajectory/trajectory_plots.hpp"

namespace parkbench::cli {

namespace fs = std::filesystem;
using nlohmann::json;

int run_watch(const EvalRun& run, const std::vector<Scenario>& scenarios) {
  WatchOptions watch;
  watch.run_dir = *run.flags.watch;
  watch.period_s = run.flags.period.value_or(watch.period_s);
  spdlog::info("watching {}/checkpoints every {} s", watch.run_dir.string(), watch.period_s);
  watch_checkpoints(watch, [&](const std::string& policy, const std::string& label) {
    json with_policy = run.config;
    with_policy["policy"] = policy;
    return evaluate_repeats(run.comm, scenarios, run.planner, with_policy, run.options, run.repeats,
                            run.first_seed, label)
        .report.summary;
  });
  return 0;
}

namespace {

//! What the folder run shows and writes besides the report: its label and --track's results.
struct FolderResult {
  std::string label;
  std::vector<trajectory::TrackedCase> tracked;  //!< --track: one per case of the report
  trajectory::TrackSummary track_summary;
};

//! The table row (with --track the tracking table), then every failed case with its reason.
void print_folder_report(const EvalRun& run, const eval::EvalReport& report,
                         const FolderResult& result) {
  const bool track = run.flags.track;
  std::cout << eval::format_table({{result.label, report.summary, report.cl, report.chunking,
                                    track ? trajectory::track_column(result.track_summary) : ""}});
  if (track)
    std::cout << "\ntracked (the planned successes driven in closed loop):\n\n"
              << trajectory::format_track_table({{result.label, result.track_summary}})
              << "\ntracked failures ("
              << result.track_summary.planned - result.track_summary.tracked << "):\n"
              << trajectory::format_track_failures(result.tracked);
  std::cout << "\nfailed cases (" << report.summary.n - report.summary.successes << "):\n";
  for (const auto& c : report.cases) {
    if (c.metrics.success) continue;
    std::string why = to_string(c.metrics.status);
    if (c.metrics.status == PlanStatus::Success)
      why += c.metrics.reached ? " but the path collides" : " but misses the target";
    if (c.start_kept) why += " (no clear shifted start: logged start used)";
    std::cout << "  " << c.scenario << "  " << why << "  (" << c.metrics.time_s << " s)  "
              << c.plan.message << '\n';
  }
  std::cout << std::flush;
}

//! --svg-dir: each case's scene with its path (and the search's expanded nodes), as
//! CASE.svg (CASE_seedS.svg with --repeat); with --track its speed and curvature plots beside.
void write_case_svgs(const EvalRun& run, const Pooled& pooled,
                     const std::vector<Scenario>& scenarios, const FolderResult& result) {
  const std::string& svg_dir = *run.flags.svg_dir;
  const eval::EvalReport& report = pooled.report;
  // The folder was made before the work (cli::prepare_outputs).
  write_output({"--svg-dir", svg_dir, true}, [&] {
    for (std::size_t k = 0; k < report.cases.size(); ++k) {
      const auto& c = report.cases[k];
      Scenario shown = scenarios[pooled.case_scenario[k]];
      shown.start = c.start;
      const std::string stem =
          run.repeats > 1
              ? c.scenario + "_seed" + std::to_string(run.first_seed + k / scenarios.size())
              : c.scenario;
      render::SvgOptions svg;
      svg.title = result.label + ": " + c.scenario + "  " + to_string(c.metrics.status) +
                  (c.metrics.success ? "" : " (failed)");
      svg.path = c.plan.path;
      svg.expanded = c.plan.expanded;  // a search's expanded nodes, grey
      svg.footprints_every_m = 2.0;
      svg.draw_points = false;  // the polylines show the same contours at a fraction of the size
      render::save_svg(render::scenario_svg(shown, svg), fs::path(svg_dir) / (stem + ".svg"));
      if (k < result.tracked.size() && result.tracked[k].planned) {  // --track: beside the path
        const auto& trajectory = result.tracked[k].trajectory;
        io::write_file_atomically(fs::path(svg_dir) / (stem + "_speed.svg"),
                                  trajectory::speed_plot_svg(trajectory, c.scenario + ": speed"));
        io::write_file_atomically(
            fs::path(svg_dir) / (stem + "_curvature.svg"),
            trajectory::curvature_plot_svg(trajectory, c.scenario + ": curvature"));
      }
    }
  });
}

//! The files asked for, after the table: a failed write loses nothing shown.
void write_folder_files(const EvalRun& run, const CompareFlags& compare, const Pooled& pooled,
                        const std::vector<Scenario>& scenarios, const FolderResult& result) {
  const EvalFlags& flags = run.flags;
  const eval::EvalReport& report = pooled.report;
  if (flags.json) {
    json document = json::parse(eval::report_to_json(report));
    if (flags.track)
      document["track"] =
          json::parse(trajectory::tracking_to_json(result.track_summary, result.tracked));
    write_json_report(*flags.json, std::move(document), run.facts, run.options);
  }
  if (flags.csv)
    write_output({"--csv", *flags.csv}, [&] { eval::save_report_csv(report, *flags.csv); });
  if (flags.svg_dir) write_case_svgs(run, pooled, scenarios, result);
  if (compare.paths_dir) write_paths(*compare.paths_dir, report);
  if (compare.budget_plot)
    write_output({"--budget-plot", *compare.budget_plot}, [&] {
      io::write_file_atomically(
          *compare.budget_plot,
          success_by_time_svg({{result.label, report}}, run.options.plan.time_budget_s,
                              result.label + ": cases solved within the budget"));
    });
}

}  // namespace

int run_folder(const EvalRun& run, const CompareFlags& compare,
               const std::vector<Scenario>& scenarios) {
  const EvalFlags& flags = run.flags;
  Pooled pooled = evaluate_repeats(run.comm, scenarios, run.planner, run.config, run.options,
                                   run.repeats, run.first_seed, run.planner);
  if (!run.comm.is_root()) return 0;  // rank 0 writes the one table and the files
  eval::EvalReport& report = pooled.report;

  FolderResult result;
  result.label = flags.label.value_or(run.planner);
  if (!flags.label && flags.preset) result.label += " (" + *flags.preset + ")";
  report.label = result.label;
  report.cl = flags.cl.value_or("✗");
  report.chunking = flags.chunking.value_or("✗");
  if (const auto policy = run.config.find("policy");
      policy != run.config.end() && policy->is_string()) {
    const PolicyColumns c = policy_columns(policy->get<std::string>());
    if (!flags.cl) report.cl = c.cl;
    if (!flags.chunking) report.chunking = c.chunking;
  }
  if (flags.track) {
    std::vector<Scenario> scenes;
    for (const std::size_t i : pooled.case_scenario) scenes.push_back(scenarios[i]);
    result.tracked = track_cases(std::move(scenes), report, run.options, flags,
                                 flags.vehicle && *flags.vehicle == "tpcap");
    result.track_summary = trajectory::summarize_tracking(result.tracked);
  }
  print_folder_report(run, report, result);
  write_folder_files(run, compare, pooled, scenarios, result);
  return 0;
}

}  // namespace parkbench::cli
