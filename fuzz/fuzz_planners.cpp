// Random small scenes through every planner of the registry and every RL preset, on small
// budgets: random polylines; start and goal anywhere (inside obstacles too, equal, far apart);
// tiny and huge scenes. Each plan must end in a valid status (or a parkbench::Error for a scene
// too large), and every reported success must be a success by the evaluation's own check
// (score::evaluate_case: reaches the target and no path pose collides with any obstacle).
#include <fuzzer/FuzzedDataProvider.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/io/detail/polyline_ops.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/trainer.hpp"
#include "parkbench/score/metrics.hpp"

using namespace parkbench;

namespace {

struct Entry {
  std::string label;
  std::unique_ptr<Planner> planner;
};
std::vector<Entry> g_planners;

Scenario open_scene() {
  Scenario s;
  s.start = {0.0, 0.0, 0.0};
  s.target = {6.0, 2.0, 0.0};
  s.obstacles.push_back({{{-10.0, 8.0}, {10.0, 8.0}}});
  detail::interpolate_polyline(s.obstacles.front(), 0.1, s.obstacle_points);
  return s;
}

// An untrained policy written once to a temp file, so that "rl" goes through the registry.
std::string policy_file() {
  rl::TrainConfig c;
  c.num_envs = 1;
  c.num_threads = 1;
  rl::Trainer trainer(c, make_worlds({open_scene()}, c.env));
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("parkbench_fuzz_policy_" + std::to_string(::getpid()) + ".pbck");
  rl::save_checkpoint(file, trainer.export_policy());
  return file.string();
}

Pose pose(FuzzedDataProvider& in, double scale) {
  return {in.ConsumeFloatingPointInRange(-scale, scale),
          in.ConsumeFloatingPointInRange(-scale, scale), in.ConsumeFloatingPointInRange(-3.2, 3.2)};
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::quiet();
  const std::string policy = policy_file();
  for (const PlannerEntry& e : planner_entries()) {
    if (e.name == "rl") {
      for (const std::string& preset : RlPlannerConfig::preset_names())
        g_planners.push_back(
            {"rl/" + preset,
             make_planner(
                 "rl", nlohmann::json{{"policy", policy}, {"preset", preset}, {"max_steps", 80}})});
    } else if (e.name == "rl_search") {
      // The policy's tree, then Hybrid A*, each with a budget in expansions.
      g_planners.push_back(
          {e.name,
           make_planner(e.name, nlohmann::json{{"policy", policy},
                                               {"max_steps", 80},
                                               {"max_expansions", 50},
                                               {"search_fallback", {{"max_expansions", 3000}}}})});
    } else {
      // An expansion budget where the planner has one (Hybrid A*, primitive A*); else its
      // defaults, bounded by the time budget.
      std::unique_ptr<Planner> planner;
      try {
        planner = make_planner(e.name, nlohmann::json{{"max_expansions", 3000}});
      } catch (const Error&) {
        planner = make_planner(e.name, nlohmann::json::object());
      }
      g_planners.push_back({e.name, std::move(planner)});
    }
  }
  std::filesystem::remove(policy);  // the planners hold the loaded policy
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  // Tiny (a metre) to huge (a few km) scenes.
  const double scales[] = {1.0, 8.0, 20.0, 60.0, 400.0, 3000.0};
  const double scale = scales[in.ConsumeIntegralInRange<int>(0, 5)];
  Scenario s;
  s.name = "fuzz";
  const int lines = in.ConsumeIntegralInRange<int>(0, 4);
  for (int i = 0; i < lines; ++i) {
    Polyline line;
    const int nodes = in.ConsumeIntegralInRange<int>(1, 6);
    for (int k = 0; k < nodes; ++k)
      line.nodes.push_back({in.ConsumeFloatingPointInRange(-scale, scale),
                            in.ConsumeFloatingPointInRange(-scale, scale)});
    s.obstacles.push_back(line);
  }
  // The loader's spacing, coarser on huge scenes (kept under ~10^5 points).
  const double spacing = std::max(0.1, scale / 250.0);
  for (const Polyline& line : s.obstacles)
    detail::interpolate_polyline(line, spacing, s.obstacle_points);
  if (s.obstacles.empty()) s = open_scene();  // an empty obstacle list is not a scene
  s.target = pose(in, scale);
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0:
      s.start = s.target;
      break;   // equal
    case 1: {  // on an obstacle node
      const Point2 p = s.obstacles.front().nodes.front();
      s.start = {p.x, p.y, in.ConsumeFloatingPointInRange(-3.2, 3.2)};
      break;
    }
    case 2:
      s.start = pose(in, scale * 10.0);
      break;  // far apart
    default:
      s.start = pose(in, scale);
      break;
  }
  Entry& entry = g_planners[in.ConsumeIntegralInRange<std::size_t>(0, g_planners.size() - 1)];
  PlanOptions options;
  options.time_budget_s = 0.3;
  PlanResult r;
  try {
    r = entry.planner->plan(s, options);
  } catch (const Error&) {
    return 0;  // e.g. a scene whose grid would be too large: a clear error
  }
  const int status = static_cast<int>(r.status);
  if (status < 0 || status > static_cast<int>(PlanStatus::InvalidInput)) std::abort();
  if (r.status == PlanStatus::Success) {
    const score::SuccessCriteria criteria;
    const CollisionChecker all(s, criteria.vehicle, criteria.collision);
    const score::CaseMetrics m = score::evaluate_case(s, r, r.time_s, all, criteria);
    if (!m.success) {
      std::fprintf(stderr,
                   "%s reported success, the evaluation says: reached %d, collision-free %d\n",
                   entry.label.c_str(), m.reached ? 1 : 0, m.collision_free ? 1 : 0);
      std::abort();
    }
  }
  return 0;
}
