// The named vehicle presets (ParkBench car, TPCAP car) in C++ and in JSON configs.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/core/vehicle.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/parkbench.hpp"

using namespace parkbench;
using nlohmann::json;

TEST_CASE("the TPCAP car preset has the competition's geometry", "[vehicle]") {
  const VehicleParams t = VehicleParams::tpcap();
  REQUIRE_NOTHROW(t.validate());
  CHECK(t.wheelbase == 2.8);
  CHECK(t.width == 1.942);
  CHECK(t.rear_overhang == 0.929);
  CHECK(t.front_overhang - t.wheelbase == Approx(0.96));  // ahead of the front axle
  CHECK(t.length == Approx(4.689));
  CHECK(t.max_steer_rad == 0.75);
  CHECK(t.min_turning_radius() == Approx(2.8 / std::tan(0.75)));  // README: about 3.0 m
  // A plain rectangle: the corner (front, left) is inside the footprint.
  const Footprint fp(t);
  CHECK(fp.contains_local({t.front_overhang - 1e-9, 0.5 * t.width - 1e-9}));
  CHECK_FALSE(fp.contains_local({t.front_overhang + 1e-6, 0.0}));

  const VehicleParams p = VehicleParams::parkbench();
  CHECK(p.wheelbase == 3.0);
  CHECK(p.width == 2.0);
  CHECK(VehicleParams::preset("parkbench").length == p.length);
  CHECK(VehicleParams::preset("tpcap").width == t.width);
  REQUIRE_THROWS_WITH(VehicleParams::preset("truck"),
                      Catch::Contains("unknown vehicle preset 'truck' (known: parkbench, tpcap)"));
}

TEST_CASE("vehicle presets in JSON: the preset first, then single keys", "[vehicle][config_json]") {
  const VehicleParams t = json{{"preset", "tpcap"}}.get<VehicleParams>();
  CHECK(t.wheelbase == 2.8);
  CHECK(t.crop_l == 0.0);
  const VehicleParams wide =
      json{{"preset", "tpcap"}, {"max_steer_deg", 40.0}}.get<VehicleParams>();
  CHECK(wide.wheelbase == 2.8);
  CHECK(wide.max_steer_rad == Approx(deg_to_rad(40.0)));
  // The loader config takes it too, as any config holding a vehicle does.
  const LoaderConfig loader = json{{"vehicle", {{"preset", "tpcap"}}}}.get<LoaderConfig>();
  CHECK(loader.vehicle.width == 1.942);
  REQUIRE_THROWS_WITH(json({{"preset", "bus"}}).get<VehicleParams>(),
                      Catch::Contains("config key 'preset': unknown vehicle "
                                      "preset 'bus'"));
  REQUIRE_THROWS_WITH(json({{"preset", 3}}).get<VehicleParams>(), Catch::Contains("preset"));
}
