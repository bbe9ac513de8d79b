// VehicleParams: the paper's defaults (appendix B) and validate() messages naming the field.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "parkbench/core/error.hpp"
#include "parkbench/core/vehicle.hpp"

using namespace parkbench;
using Catch::Contains;

TEST_CASE("defaults are the paper's vehicle", "[vehicle]") {
  const VehicleParams v;
  CHECK(v.wheelbase == 3.0);
  CHECK(v.width == 2.0);
  CHECK(v.length == 4.95);
  CHECK(v.rear_overhang == 1.025);
  CHECK(v.front_overhang == 3.925);
  CHECK(rad_to_deg(v.max_steer_rad) == Approx(32.0).margin(1e-12));
  CHECK(v.crop_l == 0.3);
  CHECK(v.crop_w == 0.2);
  CHECK(v.min_turning_radius() == Approx(4.801003587123152).margin(1e-9));
  CHECK_NOTHROW(v.validate());
}

TEST_CASE("validate names the bad field and its value", "[vehicle]") {
  auto with = [](auto change) {
    VehicleParams v;
    change(v);
    return v;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_AS(with([](VehicleParams& v) { v.width = 0.0; }).validate(), Error);
  REQUIRE_THROWS_WITH(with([](VehicleParams& v) { v.wheelbase = 0.0; }).validate(),
                      Contains("[parkbench] VehicleParams.wheelbase = 0"));
  REQUIRE_THROWS_WITH(with([&](VehicleParams& v) { v.width = nan; }).validate(),
                      Contains("VehicleParams.width = nan"));
  REQUIRE_THROWS_WITH(with([](VehicleParams& v) { v.rear_overhang = -1.0; }).validate(),
                      Contains("VehicleParams.rear_overhang = -1"));
  REQUIRE_THROWS_WITH(with([](VehicleParams& v) { v.length = 5.0; }).validate(),
                      Contains("length = 5: must equal rear_overhang + front_overhang"));
  REQUIRE_THROWS_WITH(with([](VehicleParams& v) { v.wheelbase = 4.0; }).validate(),
                      Contains("front_overhang = 3.925"));
  REQUIRE_THROWS_WITH(with([](VehicleParams& v) { v.max_steer_rad = 0.0; }).validate(),
                      Contains("max_steer_rad = 0"));
  REQUIRE_THROWS_WITH(with([](VehicleParams& v) { v.max_steer_rad = deg_to_rad(85.0); }).validate(),
                      Contains("max_steer_rad"));
  REQUIRE_THROWS_WITH(with([](VehicleParams& v) { v.crop_l = 2.5; }).validate(),
                      Contains("crop_l = 2.5"));
  REQUIRE_THROWS_WITH(with([](VehicleParams& v) { v.crop_w = -0.1; }).validate(),
                      Contains("crop_w = -0.1"));
  // Zero crops (a plain rectangle) are allowed.
  CHECK_NOTHROW(with([](VehicleParams& v) { v.crop_l = v.crop_w = 0.0; }).validate());
}
