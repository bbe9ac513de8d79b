// Path JSON ({"path": [{"x", "y", "heading", "steer", "direction"}, ...]}): parse_path, and the
// round trip of whatever it accepted.
#include <cstdlib>

#include "fuzz_support.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/io/path_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  parkbench::fuzz::quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace parkbench;
  try {
    const std::vector<PathPoint> path = io::parse_path(fuzz::text_of(data, size), "fuzz.json");
    const std::vector<PathPoint> again = io::parse_path(io::path_to_json(path), "round trip");
    if (again.size() != path.size()) std::abort();
  } catch (const Error&) {
  }
  return 0;
}
