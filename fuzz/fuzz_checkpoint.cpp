// Checkpoint and exported-policy files (.pbck): deserialize_checkpoint, the network blob on its
// own, and an RlPlanner built from whatever loaded (its env, chunking and network together).
#include "fuzz_support.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/learned/rl_planner.hpp"
#include "parkbench/rl/checkpoint.hpp"
#include "parkbench/rl/network_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  parkbench::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace parkbench;
  const std::string bytes = fuzz::text_of(data, size);
  try {
    (void)rl::deserialize_network(bytes, "fuzz network");
  } catch (const Error&) {
  }
  try {
    const rl::Checkpoint c = rl::deserialize_checkpoint(bytes, "fuzz.pbck");
    RlPlannerConfig config = RlPlannerConfig::preset("retry");
    const RlPlanner planner(c, config);
    (void)planner;
  } catch (const Error&) {
  }
  return 0;
}
