// ParkBench scenario JSON: parse_scenario, then a World (collision checker, point grid, bounds)
// from whatever it accepted.
#include "fuzz_support.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/scenario_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  parkbench::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const parkbench::Scenario s =
        parkbench::parse_scenario(parkbench::fuzz::text_of(data, size), "fuzz.json");
    const parkbench::World world(s, parkbench::EnvConfig{});
    (void)world.checker().collides(s.start);
  } catch (const parkbench::Error&) {
  }
  return 0;
}
