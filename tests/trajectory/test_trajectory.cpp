// The time-stamped trajectory: durations worked out by hand, a stop at every gear change, the
// cruise speed the steering rate allows, the limits at every sample, and its CSV and JSON files.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "parkbench/io/atomic_file.hpp"
#include "parkbench/trajectory/trajectory.hpp"
#include "parkbench/trajectory/trajectory_io.hpp"
#include "parkbench/trajectory/trajectory_plots.hpp"
#include "test_support.hpp"
#include "trajectory_test_paths.hpp"

using namespace parkbench;
using namespace parkbench::trajectory;

namespace {
//! 4 m forward, then 4 m back along the same line: two straight segments.
Trajectory there_and_back() {
  std::vector<PathPoint> path;
  test::drive_exact(path, 0.0, 4.0, 1);
  test::drive_exact(path, 0.0, 4.0, -1);
  return make_trajectory(smooth_path(path, Scenario{}, VehicleParams{}), VehicleParams{});
}
}  // namespace

TEST_CASE("trajectory: two straight segments, timed by hand", "[trajectory]") {
  const Trajectory t = there_and_back();
  REQUIRE(t.segments.size() == 2);
  // With the default limits V = 2, A = 1, J = 2 each 4 m segment is too short to cruise: it
  // peaks at v = (-A^2/J + sqrt(A^4/J^2 + 4 A L)) / 2 and lasts 2 (v / A + A / J).
  const double v = 0.5 * (-0.5 + std::sqrt(0.25 + 16.0));
  const double segment = 2.0 * (v + 0.5);
  CHECK(t.segments[0].profile.duration_s() == Approx(segment));
  CHECK(t.segments[0].cruise_mps == Approx(2.0));
  // Straight both ways: no steering to turn, so the stop is the shortest one (0.5 s).
  CHECK(t.segments[0].stop_s == Approx(0.5));
  CHECK(t.segments[1].start_s == Approx(segment + 0.5));
  CHECK(t.duration_s() == Approx(2.0 * segment + 0.5));
  double last = -1.0;
  for (const TrajectoryPoint& p : t.points) {
    CHECK(p.t_s > last);
    last = p.t_s;
    CHECK(p.gear == (p.segment == 0 ? 1 : -1));
    CHECK(p.v_mps * p.gear >= 0.0);  // signed by the gear: negative in reverse
  }
  // The cusp: at rest at x = 4 m between the two segments.
  const TrajectoryPoint cusp = t.segments[0].at(t.segments[0].end_s() + 0.1);
  CHECK(cusp.pose.x == Approx(4.0));
  CHECK(cusp.v_mps == 0.0);
  const TrajectoryPoint back = t.segments[1].at(t.segments[1].start_s + 0.5 * segment);
  CHECK(back.pose.x == Approx(2.0));
  CHECK(back.v_mps == Approx(-v));
  CHECK(t.points.back().pose.x == Approx(0.0).margin(1e-9));
  CHECK(limit_usage(t).within(MotionLimits{}, VehicleParams{}));
}

TEST_CASE("trajectory: the steering rate sets the cruise speed, and the stop turns the wheel",
          "[trajectory]") {
  // A kept segment whose steering jumps from 0 to kappa = 0.15 between two poses 0.1 m apart:
  // |d steer| = atan(3 * 0.15) over 0.1 m, so v <= 0.5 rad/s * 0.1 m / atan(0.45).
  std::vector<PathPoint> path;
  test::drive_exact(path, 0.0, 2.0, 1);
  test::drive_exact(path, 0.15, 2.0, 1);
  SmoothedPath kept;
  kept.segments.push_back(trajectory::detail::keep_segment(path, VehicleParams{}));
  const Trajectory t = make_trajectory(kept, VehicleParams{});
  CHECK(t.segments[0].cruise_mps == Approx(0.5 * 0.1 / std::atan(0.45)).epsilon(1e-3));
  CHECK(limit_usage(t).within(MotionLimits{}, VehicleParams{}));

  // Forward ending at full left, then reverse starting straight: the stop lasts as long as the
  // wheel takes to turn back at 0.5 rad/s.
  std::vector<PathPoint> two;
  const double kappa = 0.2;
  test::drive_exact(two, kappa, 3.0, 1);
  test::drive_exact(two, 0.0, 3.0, -1);
  SmoothedPath as_planned;
  for (const auto& segment : split_gear_segments(two))
    as_planned.segments.push_back(trajectory::detail::keep_segment(segment, VehicleParams{}));
  const Trajectory u = make_trajectory(as_planned, VehicleParams{});
  REQUIRE(u.segments.size() == 2);
  CHECK(u.segments[0].stop_s == Approx(std::atan(3.0 * kappa) / 0.5));
  const LimitUsage used = limit_usage(u);
  CHECK(used.max_steer_rate_radps <= 0.5 + 1e-9);
  CHECK(used.max_steer_rad == Approx(std::atan(3.0 * kappa)));
  CHECK(used.within(MotionLimits{}, VehicleParams{}));
  MotionLimits slower;
  slower.max_speed_mps = 0.5 * used.max_speed_mps;
  CHECK_FALSE(used.within(slower, VehicleParams{}));
}

TEST_CASE("trajectory: CSV and JSON files", "[trajectory][io]") {
  const Trajectory t = there_and_back();
  const std::string csv = trajectory_to_csv(t);
  CHECK(csv.rfind("t_s,x_m,y_m,yaw_rad,v_mps,a_mps2,steer_rad,gear\n", 0) == 0);
  CHECK(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) == t.points.size() + 1);
  const nlohmann::json j = nlohmann::json::parse(trajectory_to_json(t));
  CHECK(j["duration_s"].get<double>() == Approx(t.duration_s()));
  REQUIRE(j["segments"].size() == 2);
  CHECK(j["segments"][1]["gear"] == -1);
  CHECK(j["segments"][0]["outcome"] == "smoothed");
  REQUIRE(j["points"].size() == t.points.size());
  CHECK(j["points"].back()["x_m"].get<double>() == Approx(0.0).margin(1e-9));

  const test::TempDir dir("trajectory_io");
  save_trajectory_csv(t, dir.path / "t.csv");
  save_trajectory_json(t, dir.path / "t.json");
  CHECK(io::read_file(dir.path / "t.csv") == csv);
  CHECK(io::read_file(dir.path / "t.json") == trajectory_to_json(t));
  REQUIRE_THROWS_WITH(save_trajectory_csv(t, dir.path / "missing" / "t.csv"),
                      Catch::Contains("missing"));

  const std::string speed = speed_plot_svg(t, "there and back");
  CHECK(speed.find("<svg") != std::string::npos);
  CHECK(speed.find("there and back") != std::string::npos);
  CHECK(speed.find("reverse") != std::string::npos);  // the gear change is marked
  CHECK(curvature_plot_svg(t).find("steering") != std::string::npos);
}

TEST_CASE("trajectory: configs are validated with the field and value named", "[trajectory]") {
  TrajectoryConfig c;
  c.dt_s = 0.0;
  REQUIRE_THROWS_WITH(c.validate(), Catch::Contains("TrajectoryConfig.dt_s = 0"));
  MotionLimits m;
  m.max_jerk_mps3 = -2.0;
  REQUIRE_THROWS_WITH(m.validate(), Catch::Contains("MotionLimits.max_jerk_mps3 = -2"));
  CHECK(MotionLimits::tpcap().max_speed_mps == 2.5);
  CHECK(MotionLimits::tpcap().max_steer_rate_radps == 0.5);
  CHECK(make_trajectory(SmoothedPath{}, VehicleParams{}).points.empty());
}
