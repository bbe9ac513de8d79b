// The evaluation metrics against hand-computed values.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/score/metrics.hpp"

using namespace parkbench;
using namespace parkbench::score;

namespace {
PathPoint pt(double x, double y, double heading, int direction) {
  return {{x, y, heading}, 0.0, direction};
}
}  // namespace

TEST_CASE("path_length and count_pivots", "[metrics]") {
  CHECK(path_length({}) == 0.0);
  CHECK(count_pivots({}) == 0);
  // 3-4-5 triangle legs: 3 forward, then 4 reverse, then back to the start (5) forward.
  const std::vector<PathPoint> path{pt(0, 0, 0, 1), pt(3, 0, 0, 1), pt(3, 4, 0, -1),
                                    pt(0, 0, 0, 1)};
  CHECK(path_length(path) == Approx(12.0));
  CHECK(count_pivots(path) == 2);
  // Direction 0 (no motion) is skipped, so it neither adds nor hides a pivot.
  const std::vector<PathPoint> with_zero{pt(0, 0, 0, 1),  pt(1, 0, 0, 0), pt(2, 0, 0, 1),
                                         pt(1, 0, 0, -1), pt(0, 0, 0, 0), pt(-1, 0, 0, -1)};
  CHECK(count_pivots(with_zero) == 1);
}

TEST_CASE("reaches_target uses the geometric centre and the heading", "[metrics]") {
  SuccessCriteria c;
  const Pose target{10.0, 5.0, 0.5};
  CHECK(reaches_target(target, target, c));
  CHECK(reaches_target({10.15, 5.0, 0.5}, target, c));
  CHECK_FALSE(reaches_target({10.25, 5.0, 0.5}, target, c));
  CHECK(reaches_target({10.0, 5.0, 0.5 + deg_to_rad(2.9)}, target, c));
  CHECK_FALSE(reaches_target({10.0, 5.0, 0.5 - deg_to_rad(3.1)}, target, c));
  // A heading error moves the centre too: 3 deg at the 1.45 m centre offset is 0.076 m.
  const double offset = c.vehicle.center_offset();
  CHECK(offset == Approx(1.45));
  CHECK(center_distance({0, 0, 0}, {0, 0, deg_to_rad(3.0)}, c.vehicle) ==
        Approx(2.0 * offset * std::sin(deg_to_rad(1.5))));
  // Headings wrap: -pi and +pi are the same.
  CHECK(reaches_target({0, 0, -kPi + 0.01}, {0, 0, kPi - 0.01}, c));
}

TEST_CASE("evaluate_case and summarize", "[metrics]") {
  Scenario s;
  s.start = {0, 0, 0};
  s.target = {1.0, 0.0, 0.0};
  s.obstacles.push_back({{{8.0, -3.0}, {8.0, 3.0}}});  // a wall 8 m ahead
  const SuccessCriteria criteria;
  const CollisionChecker checker(s, criteria.vehicle);

  PlanResult good;
  good.status = PlanStatus::Success;
  for (int i = 0; i <= 10; ++i) good.path.push_back(pt(0.1 * i, 0, 0, 1));
  const CaseMetrics g = evaluate_case(s, good, 0.5, checker, criteria);
  CHECK(g.success);
  CHECK(g.distance_m == Approx(1.0));
  CHECK(g.pivots == 0);
  CHECK(g.time_s == 0.5);

  PlanResult crash = good;  // overshoots into the wall: the front bumper is 3.925 m ahead
  crash.path.push_back(pt(4.5, 0, 0, 1));
  crash.path.push_back(pt(1.0, 0, 0, -1));
  const CaseMetrics k = evaluate_case(s, crash, 0.2, checker, criteria);
  CHECK(k.reached);
  CHECK_FALSE(k.collision_free);
  CHECK_FALSE(k.success);
  CHECK(k.pivots == 1);
  CHECK(first_collision(crash.path, checker) == 11);

  PlanResult short_of = good;
  short_of.path.pop_back();
  short_of.path.pop_back();
  short_of.path.pop_back();  // ends at 0.7 m: 0.3 m short
  const CaseMetrics m = evaluate_case(s, short_of, 0.1, checker, criteria);
  CHECK_FALSE(m.reached);
  CHECK(m.final_position_error_m == Approx(0.3));

  PlanResult none;
  none.status = PlanStatus::Timeout;
  const CaseMetrics n = evaluate_case(s, none, 10.0, checker, criteria);
  CHECK_FALSE(n.success);
  CHECK(n.status == PlanStatus::Timeout);

  const Summary sum = summarize({g, k, m, n});
  CHECK(sum.n == 4);
  CHECK(sum.successes == 1);
  CHECK(sum.success_rate == Approx(0.25));
  CHECK(sum.mean_time_s == Approx(0.5));  // over the successful case only
  CHECK(sum.mean_distance_m == Approx(1.0));
  CHECK(sum.mean_pivots == 0.0);
  CHECK(summarize({}).success_rate == 0.0);
}

TEST_CASE("SuccessCriteria validation", "[metrics]") {
  SuccessCriteria c;
  CHECK_NOTHROW(c.validate());
  c.position_tol_m = 0.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("position_tol_m = 0"));
}
