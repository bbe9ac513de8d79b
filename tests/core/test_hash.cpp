// The two hashes against published values: a change to either would silently change every
// checkpoint checksum, scene seed and env seed.
#include <catch2/catch.hpp>
#include <string>

#include "parkbench/core/hash.hpp"

using namespace parkbench;

TEST_CASE("FNV-1a 64 gives the published values and hashes a stream chunk by chunk", "[hash]") {
  // The FNV reference values (draft-eastlake-fnv): "" and "a", "foobar".
  CHECK(fnv1a("") == 0xcbf29ce484222325ULL);
  CHECK(fnv1a("a") == 0xaf63dc4c8601ec8cULL);
  CHECK(fnv1a("foobar") == 0x85944171f73967e8ULL);
  const std::string text = "foobar";
  CHECK(fnv1a(text.data() + 3, 3, fnv1a(text.data(), 3)) == fnv1a(text));
}

TEST_CASE("splitmix64 gives the reference generator's first outputs", "[hash]") {
  // Vigna's splitmix64.c from state 0: the first output, and the second (state advanced once).
  CHECK(splitmix64(0) == 0xe220a8397b1dcdafULL);
  CHECK(splitmix64(0x9E3779B97F4A7C15ULL) == 0x6e789e6aa1b965f4ULL);
  CHECK(mix64(0) == 0);
}
