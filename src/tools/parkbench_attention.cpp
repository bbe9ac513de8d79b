// parkbench_attention: what the policy looks at. Rolls the policy out from a scenario's logged
// start (as `parkbench_eval --planner rl` does) and draws, for one decision, the cross-attention
// weights over the obstacle points it observed (mean over heads), the heaviest ringed, with the
// whole path and the ego at that decision (paper Figure "attention maps").
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/render/svg_renderer.hpp"

namespace parkbench {
namespace {

constexpr const char* kUsage =
    R"(usage: parkbench_attention --policy FILE SCENARIO.json [options] -o OUT.svg

Rolls the policy out greedily from the scenario's logged start and draws the attention weights
(mean over heads) of one decision over the obstacle points the policy observed. The ego drawn in
magenta is the pose at that decision; the blue path is the whole rollout.
)";

struct Snapshot {
  int decision{-1};
  Pose pose{};
  std::vector<render::WeightedPoint> weights;
};

int attention_main(int argc, char** argv) {
  CLI::App app;
  cli::init_app(app, kUsage);
  std::string scenario_file;
  std::optional<std::string> policy, out, json_file, title;
  long wanted = 0, top_k = 20;
  bool verbose = false;
  app.add_option("SCENARIO.json", scenario_file, "the scenario to roll out")
      ->required()
      ->type_name("");
  cli::add_input_file(app, "--policy", policy, "the checkpoint or exported policy (.pbck)")
      ->required();
  app.add_option("--decision", wanted,
                 "which decision (0 = at the start; default 0); -1 = the last one")
      ->type_name("K")
      ->transform(cli::Integer)
      ->check(cli::at_least(-1));
  app.add_option("--top-k", top_k, "ring the K heaviest points (default 20, as the paper)")
      ->type_name("K")
      ->transform(cli::Integer)
      ->check(cli::in_range(0, 4096));
  app.add_option("--json", json_file,
                 "also write {\"decision\", \"pose\", \"points\": [[x, y, w], ...]} (world frame)")
      ->type_name("FILE");
  app.add_option("--title", title, "picture title (default: scenario, decision and outcome)")
      ->type_name("TEXT");
  cli::add_out(app, out, "FILE", "the SVG to write")->required();
  cli::add_verbose(app, verbose);
  if (!cli::parse(app, argc, argv)) return 0;
  cli::setup_logging(verbose);
  std::vector<cli::PathFlag> outputs{{"-o/--out", *out}};
  if (json_file) outputs.push_back({"--json", *json_file});
  cli::check_outputs(outputs, {{"SCENARIO.json", scenario_file}, {"--policy", *policy}});
  cli::prepare_outputs(outputs);

  const Scenario scenario = load_scenario(scenario_file);
  RlPlanner planner(RlPlannerConfig{*policy});
  Snapshot snap;
  int decisions = 0;
  planner.set_decision_observer([&](int decision, const ParkingEnv& env, const Observation& obs,
                                    const rl::SingleOutput& output) {
    decisions = decision + 1;
    if (wanted >= 0 && decision != wanted) return;
    snap.decision = decision;
    snap.pose = env.state().pose;
    snap.weights.clear();
    const std::vector<int>& ids = env.observed_point_indices();
    const std::vector<Point2>& pts = env.current_world().scenario().obstacle_points;
    for (std::size_t k = 0; k < ids.size(); ++k) {
      if (obs.mask[k] <= 0.5f) continue;
      snap.weights.push_back(
          {pts[static_cast<std::size_t>(ids[k])],
           static_cast<double>(output.attention_mean(static_cast<Eigen::Index>(k)))});
    }
  });
  const PlanResult plan = planner.plan(scenario, PlanOptions{});
  if (snap.decision < 0)
    throw Error("--decision " + std::to_string(wanted) + ": the rollout made only " +
                std::to_string(decisions) + " decisions (0 .. " + std::to_string(decisions - 1) +
                ")");

  Scenario shown = scenario;
  shown.start = snap.pose;  // the renderer draws the start footprint: here, the ego at K
  render::SvgOptions options;
  options.title =
      title.value_or(scenario.name + ": attention at decision " + std::to_string(snap.decision) +
                     " of " + std::to_string(decisions) + ", " + to_string(plan.status));
  options.path = plan.path;
  options.weights = snap.weights;
  options.top_k = static_cast<int>(top_k);
  options.vehicle = planner.env_config().vehicle;
  render::save_svg(render::scenario_svg(shown, options), *out);
  if (const auto& file = json_file) {
    nlohmann::json j;
    j["scenario"] = scenario.name;
    j["decision"] = snap.decision;
    j["pose"] = {snap.pose.x, snap.pose.y, snap.pose.heading_rad};
    j["points"] = nlohmann::json::array();
    for (const auto& w : snap.weights) j["points"].push_back({w.point.x, w.point.y, w.weight});
    io::write_file_atomically(*file, j.dump(1) + "\n");
  }
  std::cout << "wrote " << *out << ": decision " << snap.decision << " of " << decisions << ", "
            << snap.weights.size() << " observed points, plan " << to_string(plan.status) << '\n';
  return 0;
}

}  // namespace
}  // namespace parkbench

int main(int argc, char** argv) {
  return parkbench::cli::run_main(parkbench::attention_main, argc, argv);
}
