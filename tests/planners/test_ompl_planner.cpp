// The OMPL planners: config checks in every build; in a build with OMPL, paths judged like the
// evaluation judges them, seeding, statuses. Without OMPL, the error that names the CMake option.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/planners/ompl_planner.hpp"

using namespace parkbench;

namespace {

Scenario scene(const Pose& target) {
  Scenario s;
  s.name = "ompl_test";
  s.start = {0.0, 0.0, 0.0};
  s.target = target;
  return s;
}

void add_wall_line(Scenario& s, Point2 a, Point2 b) { s.obstacles.push_back({{a, b}}); }

//! What the evaluation requires, plus what OMPL 1.5 gets wrong by default: poses at most 0.1 m
//! apart along the curve, each direction the way the car moved.
void check_ompl_path(const Scenario& s, const PlanResult& r) {
  REQUIRE(r.status == PlanStatus::Success);
  REQUIRE(r.path.size() >= 2);
  CHECK(r.path.front().pose.x == Approx(s.start.x).margin(1e-9));
  CHECK(r.path.front().pose.y == Approx(s.start.y).margin(1e-9));
  const CollisionChecker checker(s, VehicleParams{});
  for (const PathPoint& p : r.path) REQUIRE_FALSE(checker.collides(p.pose));
  // The evaluation's goal test (score::reaches_target): centre within 0.2 m, heading within 3 deg.
  const VehicleParams car;
  const Point2 end = geometric_center(r.path.back().pose, car);
  const Point2 goal = geometric_center(s.target, car);
  CHECK(std::hypot(end.x - goal.x, end.y - goal.y) <= 0.2);
  CHECK(std::abs(angle_diff(r.path.back().pose.heading_rad, s.target.heading_rad)) <=
        deg_to_rad(3.0));
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const Pose& a = r.path[i - 1].pose;
    const Pose& b = r.path[i].pose;
    const double gap = std::hypot(b.x - a.x, b.y - a.y);
    REQUIRE(gap <= 0.1 + 1e-9);
    const double along =
        (b.x - a.x) * std::cos(a.heading_rad) + (b.y - a.y) * std::sin(a.heading_rad);
    if (std::abs(along) > 1e-4) CHECK(along * r.path[i].direction > 0.0);
  }
}

}  // namespace

TEST_CASE("OmplPlannerConfig validation", "[ompl][config]") {
  OmplPlannerConfig c;
  CHECK_NOTHROW(c.validate());
  c.motion_check_step_m = 0.5;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("motion_check_step_m = 0.5"));
  c = {};
  c.range_m = -1.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("range_m = -1"));
  c = {};
  c.heading_tol_rad = 0.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("heading_tol_rad"));
  CHECK(ompl_algorithm_from_string("bitstar") == OmplAlgorithm::BitStar);
  CHECK(std::string(to_string(OmplAlgorithm::RrtStar)) == "rrtstar");
  REQUIRE_THROWS_WITH(ompl_algorithm_from_string("prm"),
                      Catch::Contains("'prm'") && Catch::Contains("rrtconnect"));
  c = {};
  c.bounds_margin_m = NAN;
  REQUIRE_THROWS_WITH(make_ompl_planner(c), Catch::Contains("bounds_margin_m"));
}

TEST_CASE("OMPL planners plan paths the evaluation accepts", "[ompl]") {
  if (!ompl_available()) {
    REQUIRE_THROWS_WITH(make_ompl_planner({}), Catch::Contains("PARKBENCH_WITH_OMPL"));
    WARN("built without OMPL; only the error was checked");
    return;
  }
  // A three-point-turn-like problem: reversing into a bay beside a wall.
  Scenario s = scene({6.0, -5.0, kPi / 2.0});
  add_wall_line(s, {3.5, -9.0}, {3.5, -3.0});
  add_wall_line(s, {8.6, -9.0}, {8.6, -3.0});
  PlanOptions options;
  options.time_budget_s = 5.0;
  const char* name = GENERATE("rrtconnect", "rrtstar", "bitstar");
  {
    const OmplAlgorithm algorithm = ompl_algorithm_from_string(name);
    OmplPlannerConfig c;
    c.algorithm = algorithm;
    auto planner = make_ompl_planner(c);
    CHECK(planner->name() == std::string("ompl_") + to_string(algorithm));
    if (algorithm != OmplAlgorithm::RrtConnect)
      options.time_budget_s = 0.5;  // anytime: whole budget
    const PlanResult r = planner->plan(s, options);
    INFO(planner->name() << ": " << to_string(r.status) << " " << r.message);
    check_ompl_path(s, r);
  }
}

TEST_CASE("OMPL RRT-Connect: same seed, same path, and the statuses", "[ompl]") {
  if (!ompl_available()) return;
  Scenario s = scene({12.0, 3.0, kPi});
  add_wall_line(s, {6.0, -3.0}, {6.0, 1.5});
  OmplPlannerConfig c;
  c.simplify = false;  // the simplifier stops on the clock; the first solution does not
  auto a = make_ompl_planner(c);
  auto b = make_ompl_planner(c);
  PlanOptions options;
  options.time_budget_s = 5.0;
  options.seed = 7;
  const PlanResult ra = a->plan(s, options);
  (void)b->plan(scene({5.0, 0.0, 0.0}), options);  // another plan in between changes nothing
  const PlanResult rb = b->plan(s, options);
  check_ompl_path(s, ra);
  REQUIRE(ra.path.size() == rb.path.size());
  for (std::size_t i = 0; i < ra.path.size(); ++i) {
    CHECK(ra.path[i].pose.x == rb.path[i].pose.x);
    CHECK(ra.path[i].pose.heading_rad == rb.path[i].pose.heading_rad);
  }

  Scenario blocked = scene({10.0, 0.0, 0.0});
  add_wall_line(blocked, {1.0, -0.5}, {1.0, 0.5});
  CHECK(a->plan(blocked, options).status == PlanStatus::StartInCollision);
  options.time_budget_s = -1.0;
  CHECK(a->plan(s, options).status == PlanStatus::InvalidInput);
  Scenario bad = scene({NAN, 0.0, 0.0});
  options.time_budget_s = 1.0;
  CHECK(a->plan(bad, options).status == PlanStatus::InvalidInput);
  // Start already within the goal test: success without planning.
  const PlanResult here = a->plan(scene({0.05, 0.0, 0.01}), options);
  CHECK(here.status == PlanStatus::Success);
  CHECK(here.path.size() == 1);
}
