// The 51 real ParkBench files (skipped, as CTest reports, when the copy is absent).
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/footprint.hpp"
#include "parkbench/io/scenario_io.hpp"
#include "test_support.hpp"

using namespace parkbench;

TEST_CASE("all real ParkBench files load cleanly", "[scenario_io][parkbench]") {
  const auto files = test::dataset_files(test::Dataset::ParkBench);
  if (files.empty()) return;
  CHECK(files.size() == 51);
  const std::vector<Scenario> all = load_scenario_dir(test::shared_dir());
  REQUIRE(all.size() == files.size());
  const Footprint fp;
  std::size_t dropped = 0;
  for (const Scenario& s : all) {
    INFO(s.name);
    dropped += s.dropped_outliers;
    CHECK(is_finite(s.start));
    CHECK(std::abs(s.start.heading_rad) <= kPi);
    CHECK(std::abs(s.target.heading_rad) <= kPi);
    const double d = std::hypot(s.start.x - s.target.x, s.start.y - s.target.y);
    CHECK(d > 4.0);  // README: 4.9 m to 15.6 m
    CHECK(d < 16.0);
    CHECK(s.obstacle_points.size() > 100);
    double nearest = 1e9;
    for (const Point2& p : s.obstacle_points) {
      CHECK_FALSE(fp.contains_local(to_local(s.target, p)));
      nearest = std::min(nearest, std::hypot(p.x - s.target.x, p.y - s.target.y));
      CHECK(std::hypot(p.x - s.start.x, p.y - s.start.y) < 61.0 + d);
    }
    CHECK(nearest < 12.0);  // the slot's surroundings are near the target
  }
  CHECK(dropped == 18);
}

TEST_CASE("known outlier files report their outliers", "[scenario_io][parkbench]") {
  if (test::dataset_files(test::Dataset::ParkBench).empty()) return;
  const auto dir = test::shared_dir();
  CHECK(load_scenario(dir / "1735697957942334804.json").dropped_outliers == 4);
  CHECK(load_scenario(dir / "1739007408982740636.json").dropped_outliers == 4);
  CHECK(load_scenario(dir / "1743588905465857270.json").obstacles.size() > 10);  // m_targetAreas
}
