// Planner, environment, training, generator and suite config JSON: every config struct reads the
// same input (from_json, then validate()), the registry builds its planners from it, and it is
// parsed as an evaluation suite file.
#include "fuzz_support.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/eval/planner_registry.hpp"
#include "parkbench/eval/suite.hpp"
#include "parkbench/io/json_file.hpp"
#include "parkbench/io/json_limits.hpp"
#include "parkbench/parkbench.hpp"  // every config struct the fuzzer reads

namespace {
template <class T>
void read_as(const nlohmann::json& j) {
  try {
    T value{};
    parkbench::io::read_into(j, value);
    value.validate();
  } catch (const parkbench::Error&) {
  }
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  parkbench::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace parkbench;
  nlohmann::json j;
  try {
    j = io::parse_json(fuzz::text_of(data, size), "fuzz.json");
  } catch (const Error&) {
    return 0;
  }
  read_as<HybridAStarConfig>(j);
  read_as<PrimitiveSearchConfig>(j);
  read_as<EnvConfig>(j);
  read_as<LoaderConfig>(j);
  read_as<CurriculumConfig>(j);
  read_as<ActionChunkingConfig>(j);
  read_as<rl::NetworkConfig>(j);
  read_as<rl::PpoConfig>(j);
  read_as<rl::TrainConfig>(j);
  try {
    RlPlannerConfig c;
    parkbench::io::read_into(j, c);
    c.policy = "(fuzz)";  // a file is not read here: fuzz_checkpoint covers those
    c.validate();
  } catch (const Error&) {
  }
  try {
    (void)eval::parse_suite(j, "fuzz.json");
  } catch (const Error&) {
  }
  for (const char* planner : {"hybrid_astar", "primitive_astar"}) {
    try {
      (void)make_planner(planner, j);
    } catch (const Error&) {
    }
  }
  return 0;
}
