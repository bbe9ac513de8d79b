// TPCAP case CSV (branch suite's io/tpcap_io): parse_tpcap, then a World from what it accepted.
#include "fuzz_support.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/env/parking_env.hpp"
#include "parkbench/io/tpcap_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  parkbench::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const parkbench::Scenario s =
        parkbench::io::parse_tpcap(parkbench::fuzz::text_of(data, size), "fuzz.csv");
    const parkbench::World world(s, parkbench::EnvConfig{});
    (void)world.checker().collides(s.start);
  } catch (const parkbench::Error&) {
  }
  return 0;
}
