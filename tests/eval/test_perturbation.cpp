// Robustness protocol: perturbed starts and perceived points, and evaluate() judging the path in
// the true scene while the planner sees the perturbed one.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/eval/evaluation.hpp"
#include "parkbench/score/perturbation.hpp"

using namespace parkbench;

namespace {

//! A 20 m aisle with walls at y = +-4 m, points every 0.1 m, the target 10 m ahead.
Scenario aisle() {
  Scenario s;
  s.name = "aisle";
  s.start = {0.0, 0.0, 0.0};
  s.target = {10.0, 0.0, 0.0};
  for (double y : {-4.0, 4.0}) {
    s.obstacles.push_back({{{-5.0, y}, {20.0, y}}});
    for (int i = 0; i <= 250; ++i) s.obstacle_points.push_back({-5.0 + 0.1 * i, y});
  }
  return s;
}

//! Drives straight from the start it is given to the target's x and remembers what it saw.
class Recorder final : public Planner {
public:
  std::vector<Scenario>* seen;
  explicit Recorder(std::vector<Scenario>* s) : seen(s) {}
  std::string name() const override { return "recorder"; }
  PlanResult plan(const Scenario& s, const PlanOptions&) override {
    seen->push_back(s);
    PlanResult r;
    r.status = PlanStatus::Success;
    for (double x = s.start.x; x < s.target.x; x += 0.1)
      r.path.push_back({{x, s.start.y, s.start.heading_rad}, 0.0, 1});
    r.path.push_back({{s.target.x, s.start.y, s.start.heading_rad}, 0.0, 1});
    return r;
  }
};

}  // namespace

TEST_CASE("An inactive perturbation changes nothing", "[perturbation]") {
  const Scenario s = aisle();
  const score::PerturbedCase c = score::perturb(s, {}, 7);
  CHECK(c.truth.start.x == s.start.x);
  CHECK(c.perceived.obstacle_points.size() == s.obstacle_points.size());
  CHECK(c.perceived.obstacles.size() == s.obstacles.size());
  CHECK(c.start_draws == 0);
}

TEST_CASE("Shifted starts stay in range, clear and reproducible", "[perturbation]") {
  const Scenario s = aisle();
  score::Perturbation p;
  p.start_position_m = 0.3;
  p.start_heading_deg = 5.0;
  p.seed = 3;
  const CollisionChecker checker(s, VehicleParams{}, CollisionConfig{});
  bool moved = false;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const score::PerturbedCase c = score::perturb(s, p, k);
    REQUIRE(std::abs(c.truth.start.x) <= 0.3);
    REQUIRE(std::abs(c.truth.start.y) <= 0.3);
    REQUIRE(std::abs(c.truth.start.heading_rad) <= deg_to_rad(5.0) + 1e-12);
    REQUIRE_FALSE(checker.collides(c.truth.start));
    REQUIRE(c.perceived.start.x == c.truth.start.x);
    REQUIRE(c.perceived.obstacle_points.size() == s.obstacle_points.size());  // points untouched
    moved = moved || c.truth.start.x != 0.0;
    const score::PerturbedCase again = score::perturb(s, p, k);
    REQUIRE(again.truth.start.x == c.truth.start.x);
    REQUIRE(again.truth.start.heading_rad == c.truth.start.heading_rad);
  }
  CHECK(moved);
  score::Perturbation other = p;
  other.seed = 4;
  CHECK(score::perturb(s, other, 0).truth.start.x != score::perturb(s, p, 0).truth.start.x);
}

TEST_CASE("A start that cannot be shifted clear keeps the logged one", "[perturbation]") {
  Scenario s = aisle();
  // Walls 1.1 m from the centre line: any heading change of 5 deg or lateral shift hits one.
  s.obstacle_points.clear();
  s.obstacles.clear();
  for (double y : {-1.0001, 1.0001}) s.obstacles.push_back({{{-5.0, y}, {20.0, y}}});
  score::Perturbation p;
  p.start_position_m = 2.0;
  p.start_heading_deg = 60.0;
  const score::PerturbedCase c = score::perturb(s, p, 1);
  CHECK(c.start_kept);
  CHECK(c.start_draws == 100);
  CHECK(c.truth.start.x == 0.0);
}

TEST_CASE("Perceived points: thinning, noise, no polylines, target footprint kept clear",
          "[perturbation]") {
  Scenario s = aisle();
  // A row of points right at the target's sides, 1.05 m from its axis: noise pushes some inward.
  for (int i = 0; i <= 60; ++i) {
    s.obstacle_points.push_back({8.5 + 0.1 * i, 1.05});
    s.obstacle_points.push_back({8.5 + 0.1 * i, -1.05});
  }
  score::Perturbation p;
  p.point_noise_sigma_m = 0.05;
  p.keep_fraction = 0.5;
  p.seed = 9;
  const score::PerturbedCase c = score::perturb(s, p, 0);
  CHECK(c.perceived.obstacles.empty());
  CHECK(c.truth.obstacles.size() == s.obstacles.size());
  CHECK(c.truth.obstacle_points.size() == s.obstacle_points.size());
  const double kept = static_cast<double>(c.perceived.obstacle_points.size()) /
                      static_cast<double>(s.obstacle_points.size());
  CHECK(kept == Approx(0.5).margin(0.06));  // 624 points: 3 standard deviations is 0.06
  const Footprint footprint;
  for (const Point2& q : c.perceived.obstacle_points)
    REQUIRE_FALSE(footprint.contains_local(to_local(s.target, q)));

  score::Perturbation noise_only;
  noise_only.point_noise_sigma_m = 0.05;
  const score::PerturbedCase n = score::perturb(aisle(), noise_only, 0);
  REQUIRE(n.perceived.obstacle_points.size() == aisle().obstacle_points.size());
  double sum2 = 0.0;
  for (std::size_t i = 0; i < n.perceived.obstacle_points.size(); ++i)
    sum2 += std::pow(n.perceived.obstacle_points[i].y - aisle().obstacle_points[i].y, 2);
  const double sigma = std::sqrt(sum2 / static_cast<double>(n.perceived.obstacle_points.size()));
  CHECK(sigma == Approx(0.05).epsilon(0.1));
}

TEST_CASE("Invalid perturbations are rejected", "[perturbation][errors]") {
  score::Perturbation p;
  p.keep_fraction = 0.0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("keep_fraction"));
  p = {};
  p.point_noise_sigma_m = std::nan("");
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("point_noise_sigma_m"));
  p = {};
  p.start_position_m = -0.1;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("start_position_m"));
  eval::EvalOptions options;
  options.perturbation.start_heading_deg = 1e9;
  CHECK_THROWS_AS(options.validate(), Error);
}

TEST_CASE("evaluate plans on the perceived scene and judges in the true one", "[perturbation]") {
  std::vector<Scenario> seen;
  eval::EvalOptions options;
  options.perturbation.start_position_m = 0.3;
  options.perturbation.keep_fraction = 0.8;
  const eval::EvalReport report = eval::evaluate(
      {aisle()}, [&] { return std::make_unique<Recorder>(&seen); }, options);
  REQUIRE(seen.size() == 1);
  CHECK(seen[0].obstacles.empty());
  CHECK(seen[0].obstacle_points.size() < aisle().obstacle_points.size());
  const eval::CaseResult& c = report.cases[0];
  CHECK(c.start.x == seen[0].start.x);
  CHECK(c.start.y == seen[0].start.y);
  CHECK(c.start.x != 0.0);
  // The straight path ends off the target by exactly the start's lateral shift.
  CHECK(c.metrics.success == (std::abs(c.start.y) <= 0.2));
  CHECK(eval::case_key("aisle") == eval::case_key(std::string("aisle")));
  CHECK(eval::case_key("aisle") != eval::case_key("aisle2"));
}
