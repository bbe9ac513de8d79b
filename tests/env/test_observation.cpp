// ParkingEnv's observation: the ego frame, rotation, clipping and masking on hand-built scenes,
// and on real scenes the nearest points first, equal to a brute-force search.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;

namespace {
ParkingEnv observed_env(const Scenario& s, const EnvConfig& config = {}) {
  return ParkingEnv(make_worlds({s}, config), config);
}
}  // namespace

TEST_CASE("Observation: ego frame, rotation, clipping and masking", "[env][observation]") {
  Scenario s;
  s.name = "frame";
  s.start = {0.0, 0.0, 0.0};
  s.target = {6.0, 3.0, kPi / 2};
  s.obstacle_points = {{2.0, 1.0}, {30.0, 0.0}, {-3.0, -4.0}};  // the second is out of range
  EnvConfig config;
  config.observation.max_points = 4;
  ParkingEnv env = observed_env(s, config);
  const StepResult r = env.reset(0);
  const auto& ego = r.observation.ego;
  CHECK(ego[0] == Approx(0.5f));
  CHECK(ego[1] == Approx(0.25f));
  CHECK(ego[2] == Approx(0.0f).margin(1e-7));
  CHECK(ego[3] == Approx(1.0f));
  CHECK(ego[4] == 0.0f);
  CHECK(ego[5] == 0.0f);
  const auto& pts = r.observation.points;
  CHECK(pts[0] == Approx(2.0f / 12.0f));  // nearest: ahead-left
  CHECK(pts[1] == Approx(1.0f / 12.0f));
  CHECK(pts[2] == Approx(-3.0f / 12.0f));
  CHECK(pts[3] == Approx(-4.0f / 12.0f));
  CHECK(r.observation.mask == std::vector<float>{1.0f, 1.0f, 0.0f, 0.0f});
  CHECK(pts[4] == 0.0f);
  CHECK(pts[7] == 0.0f);
  CHECK(env.observed_point_indices() == std::vector<int>{0, 2});

  SECTION("rotated ego: the point (-1, 2) is ahead-left of a car facing +y") {
    ResetOptions options;
    options.start = Pose{0.0, 0.0, kPi / 2};
    Scenario rot = s;
    rot.obstacle_points = {{-1.0, 2.0}};
    rot.target = {-30.0, 40.0, 0.0};  // far away: clipped
    ParkingEnv renv = observed_env(rot, config);
    const StepResult rr = renv.reset(0, options);
    CHECK(rr.observation.points[0] == Approx(2.0f / 12.0f));
    CHECK(rr.observation.points[1] == Approx(1.0f / 12.0f));
    CHECK(rr.observation.ego[0] == 1.0f);                       // 40 m ahead
    CHECK(rr.observation.ego[1] == 1.0f);                       // 30 m left
    CHECK(rr.observation.ego[2] == Approx(0.0f).margin(1e-7));  // target heading -90 deg rel.
    CHECK(rr.observation.ego[3] == Approx(-1.0f));
  }
  for (float v : r.observation.points) CHECK(std::abs(v) <= 1.0f);
}

TEST_CASE("Observation on real scenes: nearest first, equal to brute force",
          "[env][observation][data]") {
  const auto files = test::real_scene_files();
  REQUIRE(!files.empty());
  std::vector<Scenario> scenarios;
  for (std::size_t i = 0; i < files.size(); i += 10) scenarios.push_back(load_scenario(files[i]));
  EnvConfig config;
  config.observation.selection = PointSelection::Nearest;
  ParkingEnv env(make_worlds(scenarios, config), config);
  Rng actions(7);
  StepResult r;
  env.reset(123, {}, r);
  for (int t = 0; t < 300; ++t) {
    const Scenario& s = env.current_world().scenario();
    const Pose ego = env.state().pose;
    std::vector<std::pair<double, int>> all;
    for (std::size_t i = 0; i < s.obstacle_points.size(); ++i) {
      const double dx = s.obstacle_points[i].x - ego.x, dy = s.obstacle_points[i].y - ego.y;
      if (dx * dx + dy * dy <= 144.0) all.emplace_back(dx * dx + dy * dy, static_cast<int>(i));
    }
    std::sort(all.begin(), all.end());
    const auto& idx = env.observed_point_indices();
    REQUIRE(idx.size() == std::min<std::size_t>(all.size(), 64));
    for (std::size_t k = 0; k < idx.size(); ++k) {
      REQUIRE(idx[k] == all[k].second);
      const Point2 local = to_local(ego, s.obstacle_points[static_cast<std::size_t>(idx[k])]);
      REQUIRE(r.observation.points[2 * k] == Approx(local.x / 12.0).margin(1e-6));
      REQUIRE(r.observation.points[2 * k + 1] == Approx(local.y / 12.0).margin(1e-6));
      REQUIRE(r.observation.mask[k] == 1.0f);
    }
    for (std::size_t k = idx.size(); k < 64; ++k) REQUIRE(r.observation.mask[k] == 0.0f);
    int a = static_cast<int>(actions.below(8));
    env.step(&a, r);
    if (r.terminated || r.truncated) env.reset(std::nullopt, {}, r);
  }
}
