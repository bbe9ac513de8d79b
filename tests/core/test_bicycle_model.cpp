// bicycle_step, paper Eq. (1), against values worked out by hand.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/bicycle_model.hpp"

using namespace parkbench;

namespace {
const VehicleParams kVehicle;                      // W_B = 3 m, delta_max = 32 deg
const double kTan32 = 0.62486935190932746;         // tan(32 deg)
const double kFullLockTurn = 0.08 / 3.0 * kTan32;  // heading change per 0.08 m at full lock
}  // namespace

TEST_CASE("straight ahead moves along the heading and keeps it", "[bicycle]") {
  const VehicleState s{{1.0, 2.0, 0.5}, 0.0};
  const VehicleState n = bicycle_step(s, {0.08, 0.0}, kVehicle);
  CHECK(n.pose.x == Approx(1.0 + 0.08 * std::cos(0.5)).margin(1e-15));
  CHECK(n.pose.y == Approx(2.0 + 0.08 * std::sin(0.5)).margin(1e-15));
  CHECK(n.pose.heading_rad == 0.5);
  CHECK(n.steer_rad == 0.0);
}

TEST_CASE("a full-lock step turns by ds / W_B * tan(32 deg), moving along the old heading",
          "[bicycle]") {
  const VehicleState s{{0.0, 0.0, 0.0}, deg_to_rad(32.0)};
  const VehicleState n = bicycle_step(s, {0.08, 0.0}, kVehicle);
  CHECK(n.pose.x == Approx(0.08).margin(1e-15));  // the old heading, 0, sets the move
  CHECK(n.pose.y == Approx(0.0).margin(1e-15));
  CHECK(n.pose.heading_rad == Approx(0.016663182717582065).margin(1e-15));
  CHECK(kFullLockTurn == Approx(0.016663182717582065).margin(1e-15));
  CHECK(kVehicle.min_turning_radius() == Approx(3.0 / kTan32).margin(1e-12));
}

TEST_CASE("steering is clamped to +-32 deg before the move", "[bicycle]") {
  const VehicleState left{{0.0, 0.0, 0.0}, deg_to_rad(30.0)};
  const VehicleState n = bicycle_step(left, {0.08, deg_to_rad(8.0)}, kVehicle);
  CHECK(n.steer_rad == Approx(deg_to_rad(32.0)).margin(1e-15));
  // The clamped angle (32, not 38 deg) turns the vehicle in the same step.
  CHECK(n.pose.heading_rad == Approx(kFullLockTurn).margin(1e-15));
  CHECK(n.pose.heading_rad != Approx(0.08 / 3.0 * std::tan(deg_to_rad(38.0))).margin(1e-6));

  const VehicleState right{{0.0, 0.0, 0.0}, deg_to_rad(-30.0)};
  const VehicleState m = bicycle_step(right, {0.08, deg_to_rad(-8.0)}, kVehicle);
  CHECK(m.steer_rad == Approx(deg_to_rad(-32.0)).margin(1e-15));
  CHECK(m.pose.heading_rad == Approx(-kFullLockTurn).margin(1e-15));

  // Pre-steer (ds = 0) changes only the wheel angle.
  const VehicleState p = bicycle_step(left, {0.0, deg_to_rad(-8.0)}, kVehicle);
  CHECK(p.steer_rad == Approx(deg_to_rad(22.0)).margin(1e-15));
  CHECK(p.pose.x == 0.0);
  CHECK(p.pose.heading_rad == 0.0);
}

TEST_CASE("the heading wraps across +-pi", "[bicycle]") {
  const VehicleState s{{0.0, 0.0, kPi - 0.001}, deg_to_rad(32.0)};
  const VehicleState n = bicycle_step(s, {0.08, 0.0}, kVehicle);
  CHECK(n.pose.heading_rad == Approx(-kPi - 0.001 + kFullLockTurn).margin(1e-12));
  CHECK(n.pose.heading_rad >= -kPi);
  CHECK(n.pose.x == Approx(0.08 * std::cos(kPi - 0.001)).margin(1e-15));

  const VehicleState back{{0.0, 0.0, -kPi + 0.001}, deg_to_rad(32.0)};
  const VehicleState m = bicycle_step(back, {-0.08, 0.0}, kVehicle);
  CHECK(m.pose.heading_rad == Approx(kPi + 0.001 - kFullLockTurn).margin(1e-12));
}

TEST_CASE("reverse moves backwards and turns the other way", "[bicycle]") {
  const VehicleState s{{5.0, -1.0, kPi / 2.0}, deg_to_rad(32.0)};
  const VehicleState n = bicycle_step(s, {-0.08, 0.0}, kVehicle);
  CHECK(n.pose.x == Approx(5.0).margin(1e-15));
  CHECK(n.pose.y == Approx(-1.08).margin(1e-15));
  CHECK(n.pose.heading_rad == Approx(kPi / 2.0 - kFullLockTurn).margin(1e-15));

  // Forward then reverse with the same steering returns to the start.
  const VehicleState there = bicycle_step({{0.0, 0.0, 0.3}, 0.2}, {0.08, 0.0}, kVehicle);
  const VehicleState back = bicycle_step(there, {-0.08, 0.0}, kVehicle);
  CHECK(back.pose.heading_rad == Approx(0.3).margin(1e-15));
  // The move uses the heading before the step, so the position is off by a second-order term.
  CHECK(std::hypot(back.pose.x, back.pose.y) < 0.08 * 0.08 / 3.0 * std::tan(0.2) * 1.01);
}
