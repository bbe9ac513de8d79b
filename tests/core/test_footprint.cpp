// Footprint: the 8-vertex cropped rectangle of paper appendix B.
#include <catch2/catch.hpp>
#include <cmath>

#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"

using namespace parkbench;

TEST_CASE("vertices are the appendix B matrix for the paper's parameters", "[footprint]") {
  const Footprint footprint;  // L_B 1.025, L_F 3.925, W 2, crop_l 0.3, crop_w 0.2
  const Point2 expected[8] = {{-0.725, -1.0}, {3.625, -1.0}, {3.925, -0.8}, {3.925, 0.8},
                              {3.625, 1.0},   {-0.725, 1.0}, {-1.025, 0.8}, {-1.025, -0.8}};
  for (int i = 0; i < Footprint::kNumVertices; ++i) {
    INFO("vertex " << i);
    CHECK(footprint.vertices_local()[i].x == Approx(expected[i].x).margin(1e-12));
    CHECK(footprint.vertices_local()[i].y == Approx(expected[i].y).margin(1e-12));
  }
  // Counter-clockwise, area of the rectangle less four corner triangles.
  double twice_area = 0.0;
  for (int i = 0; i < 8; ++i) {
    const Point2 a = footprint.vertices_local()[i], b = footprint.vertices_local()[(i + 1) % 8];
    twice_area += a.x * b.y - b.x * a.y;
  }
  CHECK(0.5 * twice_area == Approx(4.95 * 2.0 - 4.0 * 0.5 * 0.3 * 0.2).margin(1e-12));
}

TEST_CASE("the geometric centre is 1.45 m ahead of the rear axle", "[footprint]") {
  const VehicleParams vehicle;
  CHECK(vehicle.center_offset() == Approx(1.45).margin(1e-12));
  const Footprint footprint(vehicle);
  CHECK(footprint.bounding_center_local().x == Approx(1.45).margin(1e-12));
  CHECK(footprint.bounding_center_local().y == 0.0);
  const Point2 c = geometric_center({10.0, -5.0, kPi / 2.0}, vehicle);
  CHECK(c.x == Approx(10.0).margin(1e-12));
  CHECK(c.y == Approx(-3.55).margin(1e-12));
  // The bounding circle reaches the chamfer ends (2.475, +-0.8) from the centre, no farther.
  CHECK(footprint.bounding_radius() == Approx(std::hypot(2.475, 0.8)).margin(1e-12));
  for (const Point2& v : footprint.vertices_local())
    CHECK(std::hypot(v.x - 1.45, v.y) <= footprint.bounding_radius() + 1e-12);
}

TEST_CASE("contains_local: inside, boundary, cropped corners, just outside", "[footprint]") {
  const Footprint footprint;
  CHECK(footprint.contains_local({0.0, 0.0}));
  CHECK(footprint.contains_local({1.45, 0.0}));
  CHECK(footprint.contains_local({3.9, 0.0}));
  for (const Point2& v : footprint.vertices_local()) CHECK(footprint.contains_local(v));
  CHECK(footprint.contains_local({2.0, 1.0}));  // on the left side
  // The rectangle's corners are cut away; 1 mm inside the rectangle there is still outside.
  CHECK_FALSE(footprint.contains_local({3.925, 1.0}));
  CHECK_FALSE(footprint.contains_local({3.924, 0.999}));
  CHECK_FALSE(footprint.contains_local({-1.024, -0.999}));
  CHECK_FALSE(footprint.contains_local({3.926, 0.0}));
  CHECK_FALSE(footprint.contains_local({-1.026, 0.0}));
  CHECK_FALSE(footprint.contains_local({0.0, 1.001}));
  CHECK_FALSE(footprint.contains_local({0.0, -1.001}));
  // Chamfer midpoint (3.775, 0.9): +-1 mm along its outward normal (0.2, 0.3) / |.|.
  const double n = std::hypot(0.2, 0.3);
  CHECK(footprint.contains_local({3.775 - 1e-3 * 0.2 / n, 0.9 - 1e-3 * 0.3 / n}));
  CHECK_FALSE(footprint.contains_local({3.775 + 1e-3 * 0.2 / n, 0.9 + 1e-3 * 0.3 / n}));
}

TEST_CASE("vertices_at places the outline at a rear-axle pose", "[footprint]") {
  const Footprint footprint;
  const Pose pose{10.0, -5.0, kPi / 2.0};
  const auto world = footprint.vertices_at(pose);
  for (int i = 0; i < Footprint::kNumVertices; ++i) {
    const Point2 v = footprint.vertices_local()[i];
    CHECK(world[i].x == Approx(10.0 - v.y).margin(1e-12));  // +90 deg: (x, y) -> (-y, x)
    CHECK(world[i].y == Approx(-5.0 + v.x).margin(1e-12));
  }
}

TEST_CASE("a footprint refuses bad vehicle parameters", "[footprint]") {
  VehicleParams vehicle;
  vehicle.crop_w = 1.5;
  REQUIRE_THROWS_WITH(Footprint(vehicle), Catch::Contains("crop_w = 1.5"));
}
