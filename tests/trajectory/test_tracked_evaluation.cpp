// The tracked judge end to end on a bundled scene: Hybrid A* plans, the plan is smoothed, timed
// and tracked, and the driven path is scored by the evaluator's own check.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "parkbench/trajectory/tracked_evaluation.hpp"
#include "test_support.hpp"

using namespace parkbench;
using namespace parkbench::trajectory;

TEST_CASE("tracked judge: a Hybrid A* plan on a bundled scene is driven into the slot",
          "[trajectory][judge]") {
  const Scenario scene = load_scenario(test::bundled_dir() / "perpendicular_slot.json");
  const auto planner = make_planner("hybrid_astar", nlohmann::json::object());
  const PlanResult plan = planner->plan(scene, {});
  REQUIRE(plan.status == PlanStatus::Success);
  const score::SuccessCriteria criteria;
  const TrackedCase c = track_case(scene, plan, criteria);
  CHECK(c.planned);
  CHECK(c.success());
  CHECK(c.driven.reached);
  CHECK(c.driven.collision_free);
  CHECK_FALSE(c.smoothed_collides);
  CHECK(c.within_limits);
  CHECK(c.max_lateral_error_m <= 0.10);
  CHECK(c.manoeuvre_s >= c.trajectory_s);
  CHECK(c.segments >= 1);

  // A plan that does not move (start on the goal) is driven by standing still.
  Scenario parked = scene;
  parked.start = parked.target;
  PlanResult stay;
  stay.status = PlanStatus::Success;
  stay.path = {{parked.target, 0.0, 1}};
  const TrackedCase still = track_case(parked, stay, criteria);
  CHECK(still.planned);
  CHECK(still.success());
  CHECK(still.segments == 0);

  // A failed plan is not tracked, and the summary counts only planned successes.
  PlanResult failed;
  failed.status = PlanStatus::NoPath;
  const TrackedCase none = track_case(scene, failed, criteria);
  CHECK_FALSE(none.planned);
  CHECK_FALSE(none.success());
  const TrackSummary s = summarize_tracking({c, none});
  CHECK(s.n == 2);
  CHECK(s.planned == 1);
  CHECK(s.tracked == 1);
  CHECK(s.tracked_rate() == 1.0);
  CHECK(s.max_lateral_error_m == c.max_lateral_error_m);
  const std::string table = format_track_table({{"hybrid_astar", s}});
  CHECK(table.find("| hybrid_astar | 1 | 100.0 |") != std::string::npos);
  CHECK(track_column(s).rfind("1/1 (100.0 %)", 0) == 0);
  CHECK(format_track_failures({c, none}).empty());  // nothing planned failed
  TrackedCase missed = c;
  missed.driven.success = missed.driven.reached = false;
  missed.driven.final_position_error_m = 0.25;
  CHECK(format_track_failures({missed}).find("misses the goal (0.250 m") != std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(tracking_to_json(s, {c, none}));
  CHECK(j["cases"][0]["final_position_error_m"].get<double>() < 0.2);
  CHECK(j["tracked"] == 1);
  CHECK(j["cases"][1]["planned"] == false);
}
