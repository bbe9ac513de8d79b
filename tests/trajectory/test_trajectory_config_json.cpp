// The trajectory configs in JSON: every field round-trips, a missing key keeps its default, and
// unknown keys, bad values and out-of-range values are errors naming the key path.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "parkbench/trajectory/trajectory_config_json.hpp"

using namespace parkbench::trajectory;
using nlohmann::json;

TEST_CASE("trajectory configs: JSON round trip and defaults", "[trajectory][config]") {
  TrackingOptions o;
  o.smoother.margin_m = 0.05;
  o.smoother.window_m = 1.5;
  o.limits = MotionLimits::tpcap();
  o.trajectory.dt_s = 0.1;
  o.tracker.kind = TrackerKind::PurePursuit;
  o.tracker.settle_s = 4.0;
  const json j = o;
  CHECK(j["tracker"]["kind"] == "pure_pursuit");
  CHECK(j["limits"]["max_speed_mps"] == 2.5);
  const TrackingOptions back = j.get<TrackingOptions>();
  CHECK(back.smoother.margin_m == 0.05);
  CHECK(back.smoother.window_m == 1.5);
  CHECK(back.limits.max_speed_mps == 2.5);
  CHECK(back.trajectory.dt_s == 0.1);
  CHECK(back.tracker.kind == TrackerKind::PurePursuit);
  CHECK(back.tracker.settle_s == 4.0);
  CHECK(json(back) == j);

  const TrackingOptions partial = json::parse(R"({"smoother": {"margin_m": 0.1}})");
  CHECK(partial.smoother.margin_m == 0.1);
  CHECK(partial.smoother.window_m == SmootherConfig{}.window_m);
  CHECK(partial.tracker.kind == TrackerKind::Stanley);
}

TEST_CASE("trajectory configs: bad JSON names the key", "[trajectory][config]") {
  auto read = [](const char* text) { return json::parse(text).get<TrackingOptions>(); };
  REQUIRE_THROWS_WITH(read(R"({"tracker": {"kind": "mpc"}})"), Catch::Contains("tracker/kind"));
  REQUIRE_THROWS_WITH(read(R"({"smoother": {"windw_m": 1}})"),
                      Catch::Contains("smoother/windw_m") && Catch::Contains("unknown key"));
  REQUIRE_THROWS_WITH(read(R"({"limits": {"max_speed_mps": "fast"}})"),
                      Catch::Contains("limits/max_speed_mps"));
  REQUIRE_THROWS_WITH(read(R"({"smoother": {"margin_m": 9}})"),
                      Catch::Contains("SmootherConfig.margin_m = 9"));
}
