// parkbench._core: the planner registry, one plan scored by the evaluator's own check, and
// evaluations written as parkbench_eval writes them.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/env/vector_env.hpp"
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/report.hpp"
#include "parkbench/io/path_io.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/score/metrics.hpp"
#include "parkbench/trajectory/trajectory.hpp"
#include "parkbench/trajectory/trajectory_config_json.hpp"
#include "parkbench/trajectory/trajectory_io.hpp"
#include "parkbench/trajectory/trajectory_plots.hpp"

namespace parkbench::python {

py::array_t<double> path_to_array(const std::vector<PathPoint>& path);
std::vector<PathPoint> array_to_path(py::handle array);

namespace {

nlohmann::json parse_planner_config(const std::string& planner, const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !(j.is_object() || j.is_null()))
    throw Error("planner '" + planner + "' config: expected a JSON object");
  return j;
}

//! make_planner with parkbench_eval's message: a bad config names the planner.
std::unique_ptr<Planner> make_named_planner(const std::string& name, const nlohmann::json& config) {
  if (!has_planner(name)) return make_planner(name, config);  // "unknown planner ... (known: ...)"
  try {
    return make_planner(name, config);
  } catch (const Error& e) {
    throw Error("planner '" + name + "' config: " + e.message());
  }
}

py::dict metrics_dict(const score::CaseMetrics& m) {
  py::dict d;
  d["success"] = m.success;
  d["reached"] = m.reached;
  d["collision_free"] = m.collision_free;
  d["distance_m"] = m.distance_m;
  d["pivots"] = m.pivots;
  d["final_position_error_m"] = m.final_position_error_m;
  d["final_heading_error_rad"] = m.final_heading_error_rad;
  return d;
}

py::dict plan(const Scenario& scene, const std::string& planner_name,
              const std::string& config_json, double time_budget_s) {
  const nlohmann::json config = parse_planner_config(planner_name, config_json);
  std::unique_ptr<Planner> planner = make_named_planner(planner_name, config);
  PlanOptions options;
  options.time_budget_s = time_budget_s;
  if (!(time_budget_s > 0.0))
    throw Error("time_budget_s = " + std::to_string(time_budget_s) + ": must be > 0");
  PlanResult result;
  score::CaseMetrics metrics;
  {
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    result = planner->plan(scene, options);
    const double time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Judged as evaluate() judges a case: against all of the scene's obstacles.
    const score::SuccessCriteria criteria;
    const CollisionChecker checker(scene, criteria.vehicle, criteria.collision);
    metrics = score::evaluate_case(scene, result, time_s, checker, criteria);
  }
  py::dict d;
  d["planner"] = planner->name();
  d["status"] = to_string(result.status);
  d["path"] = path_to_array(result.path);
  d["time_s"] = metrics.time_s;
  d["message"] = result.message;
  d["metrics"] = metrics_dict(metrics);
  return d;
}

py::dict score(const Scenario& scene, py::handle path) {
  PlanResult result;
  result.status = PlanStatus::Success;
  result.path = array_to_path(path);
  const score::SuccessCriteria criteria;
  const CollisionChecker checker(scene, criteria.vehicle, criteria.collision);
  return metrics_dict(score::evaluate_case(scene, result, 0.0, checker, criteria));
}

//! parkbench_eval's CL and Chunking columns for a policy file (src/tools/parkbench_eval.cpp,
//! policy_columns): from its chunking and whether its training started before the last stage.
std::pair<std::string, std::string> policy_columns(const std::string& file) {
  const rl::Checkpoint c = rl::load_checkpoint(file);
  const std::string chunking = c.chunking.horizon <= 1
                                   ? "✗"
                                   : "✓ (h = " + std::to_string(c.chunking.horizon) + ", " +
                                         to_string(c.chunking.mode) + ")";
  const nlohmann::json config = nlohmann::json::parse(c.config_json, nullptr, false);
  int start_stage = 1, stages = 8;
  if (config.is_object()) {
    if (config.contains("start_stage") && config["start_stage"].is_number_integer())
      start_stage = config["start_stage"].get<int>();
    if (config.contains("curriculum") && config["curriculum"].contains("stages") &&
        config["curriculum"]["stages"].is_array())
      stages = static_cast<int>(config["curriculum"]["stages"].size());
  }
  return {start_stage < stages ? "✓" : "✗", chunking};
}

std::string evaluate(const std::vector<Scenario>& scenes, const std::string& planner_name,
                     const std::string& config_json, int threads, double time_budget_s,
                     const std::string& label, const std::optional<std::string>& cl,
                     const std::optional<std::string>& chunking,
                     const std::optional<std::filesystem::path>& json_file,
                     const std::optional<std::filesystem::path>& csv_file) {
  const nlohmann::json config = parse_planner_config(planner_name, config_json);
  (void)make_named_planner(planner_name, config);  // a bad config fails before any plan
  eval::EvalOptions options;
  options.threads = threads;
  options.plan.time_budget_s = time_budget_s;
  options.validate();
  eval::EvalReport report;
  {
    py::gil_scoped_release release;
    report = eval::evaluate(
        scenes, [&] { return make_planner(planner_name, config); }, options);
  }
  report.label = label;
  report.cl = "✗";
  report.chunking = "✗";
  if (const auto policy = config.find("policy"); policy != config.end() && policy->is_string()) {
    const auto columns = policy_columns(policy->get<std::string>());
    report.cl = columns.first;
    report.chunking = columns.second;
  }
  if (cl) report.cl = *cl;
  if (chunking) report.chunking = *chunking;
  if (json_file) eval::save_report_json(report, *json_file);
  if (csv_file) eval::save_report_csv(report, *csv_file);
  return eval::report_to_json(report);
}

//! Plan.trajectory(): the path smoothed against the scene and timed (docs/trajectory.md) with
//! the car the evaluator judges; `config_json` is a TrackingOptions object (its "smoother",
//! "limits" and "trajectory" apply) read onto TPCAP's limits when `limits` is "tpcap".
py::dict plan_trajectory(const Scenario& scene, py::handle path, const std::string& config_json,
                         const std::string& limits) {
  const std::vector<PathPoint> points = array_to_path(path);
  trajectory::TrackingOptions options;
  if (limits == "tpcap")
    options.limits = trajectory::MotionLimits::tpcap();
  else if (limits != "default")
    throw Error("limits = '" + limits + "': expected 'default' or 'tpcap'");
  const nlohmann::json j = nlohmann::json::parse(config_json, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !(j.is_object() || j.is_null()))
    throw Error("trajectory config: expected a JSON object");
  if (j.is_object()) {
    try {
      parkbench::io::read_into(j, options);
    } catch (const Error& e) {
      throw Error("trajectory config: " + e.message());
    }
  }
  const VehicleParams vehicle = score::SuccessCriteria{}.vehicle;
  trajectory::Trajectory t;
  {
    py::gil_scoped_release release;
    t = trajectory::make_trajectory(
        trajectory::smooth_path(points, scene, vehicle, options.smoother), vehicle, options.limits,
        options.trajectory);
  }
  py::array_t<double> samples({static_cast<py::ssize_t>(t.points.size()), py::ssize_t{8}});
  auto s = samples.mutable_unchecked<2>();
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const trajectory::TrajectoryPoint& p = t.points[i];
    const double row[8] = {p.t_s,   p.pose.x, p.pose.y,    p.pose.heading_rad,
                           p.v_mps, p.a_mps2, p.steer_rad, static_cast<double>(p.gear)};
    for (py::ssize_t c = 0; c < 8; ++c) s(static_cast<py::ssize_t>(i), c) = row[c];
  }
  py::dict d;
  d["points"] = samples;
  d["duration_s"] = t.duration_s();
  d["json"] = trajectory::trajectory_to_json(t);
  d["csv"] = trajectory::trajectory_to_csv(t);
  d["speed_svg"] = trajectory::speed_plot_svg(t);
  d["curvature_svg"] = trajectory::curvature_plot_svg(t);
  return d;
}

}  // namespace

void bind_planning(py::module_& m) {
  m.def("planners", [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const PlannerEntry& e : planner_entries()) out.emplace_back(e.name, e.description);
    return out;
  });
  m.def(
      "planner_presets",
      [](const std::string& name) -> std::vector<std::string> {
        for (const PlannerEntry& e : planner_entries())
          if (e.name == name) return e.presets;
        (void)make_planner(name, nullptr);  // throws "unknown planner", naming the known ones
        return {};
      },
      py::arg("planner"));
  m.def("plan", &plan, py::arg("scene"), py::arg("planner"), py::arg("config_json"),
        py::arg("time_budget_s"));
  m.def("score", &score, py::arg("scene"), py::arg("path"));
  m.def("evaluate", &evaluate, py::arg("scenes"), py::arg("planner"), py::arg("config_json"),
        py::arg("threads"), py::arg("time_budget_s"), py::arg("label"), py::arg("cl"),
        py::arg("chunking"), py::arg("json_file"), py::arg("csv_file"));
  m.def(
      "path_to_json", [](py::handle path) { return io::path_to_json(array_to_path(path)); },
      py::arg("path"));
  m.def(
      "load_path",
      [](const std::filesystem::path& file) { return path_to_array(io::load_path(file)); },
      py::arg("file"));
  m.def("derive_env_seed", &derive_env_seed, py::arg("seed"), py::arg("index"));
  m.def("plan_trajectory", &plan_trajectory, py::arg("scene"), py::arg("path"),
        py::arg("config_json"), py::arg("limits"));
}

}  // namespace parkbench::python
