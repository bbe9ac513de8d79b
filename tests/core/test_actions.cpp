// ActionSet: the 8 primitives of paper appendix D and their bicycle-model controls.
#include <catch2/catch.hpp>

#include "parkbench/core/actions.hpp"
#include "parkbench/core/error.hpp"

using namespace parkbench;

TEST_CASE("eight primitives, 0.08 m per step at 0.8 m/s", "[actions]") {
  const ActionSet actions;
  REQUIRE(actions.primitives.size() == 8);
  REQUIRE(kNumPrimitives == 8);
  CHECK_NOTHROW(actions.validate());
  const double ds[8] = {0.08, 0.08, 0.08, -0.08, -0.08, -0.08, 0.0, 0.0};
  const double dsteer_deg[8] = {-8.0, 0.0, 8.0, -8.0, 0.0, 8.0, -8.0, 8.0};
  for (std::size_t i = 0; i < kNumPrimitives; ++i) {
    INFO(actions.primitives[i].name);
    const Control c = actions.control(i);
    CHECK(c.ds_m == Approx(ds[i]).margin(1e-15));
    CHECK(c.dsteer_rad == Approx(deg_to_rad(dsteer_deg[i])).margin(1e-15));
  }
}

TEST_CASE("ActionSet::validate names the bad field", "[actions]") {
  ActionSet actions;
  actions.dt_s = 0.0;
  REQUIRE_THROWS_WITH(actions.validate(), Catch::Contains("ActionSet.dt_s = 0"));
  actions = ActionSet{};
  actions.primitives[3].speed_mps = 100.0;
  REQUIRE_THROWS_WITH(actions.validate(), Catch::Contains("speed_mps = 100"));
  actions = ActionSet{};
  actions.primitives[0].dsteer_deg = -120.0;
  REQUIRE_THROWS_WITH(actions.validate(), Catch::Contains("dsteer_deg = -120"));
}
