// ByteReader's errors: what a damaged file reports, word for word (the CLIs print it as is).
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>

#include "parkbench/core/byte_stream.hpp"

using namespace parkbench;

TEST_CASE("ByteReader reports a truncated value or count with the offset", "[byte_stream]") {
  SECTION("a value past the end") {
    const std::string three_bytes(3, '\0');
    ByteReader r(three_bytes, "f.bin");
    REQUIRE_THROWS_WITH(r.get<std::uint32_t>("version"),
                        "[parkbench] f.bin: truncated while reading version (need 4 bytes at "
                        "offset 0, have 3)");
  }
  SECTION("a count the rest cannot hold, before anything is allocated") {
    ByteWriter w;
    w.put<std::uint64_t>(5);
    w.put<std::uint32_t>(7);
    ByteReader r(w.bytes(), "f.bin");
    REQUIRE_THROWS_WITH(r.get_vector<double>("a list"),
                        "[parkbench] f.bin: truncated while reading a list (5 items of 8 bytes at "
                        "offset 8, have 4)");
  }
  SECTION("what fits reads back") {
    ByteWriter w;
    w.put_vector(std::vector<double>{1.5, -2.0});
    w.put_string("abc");
    ByteReader r(w.bytes(), "f.bin");
    CHECK(r.get_vector<double>() == std::vector<double>{1.5, -2.0});
    CHECK(r.get_string() == "abc");
    CHECK(r.done());
  }
}

TEST_CASE("ByteReader checks a format's magic and version", "[byte_stream]") {
  constexpr char kMagic[8] = {'P', 'B', 'T', 'E', 'S', 'T', '\0', '\0'};
  ByteWriter w;
  w.put_bytes(kMagic, sizeof(kMagic));
  w.put<std::uint32_t>(2);
  {
    ByteReader r(w.bytes(), "t.bin");
    r.expect_magic(kMagic, "a test file");
    r.expect_version(2, "test file");
    CHECK(r.done());
  }
  ByteReader other_version(w.bytes(), "t.bin");
  other_version.expect_magic(kMagic, "a test file");
  REQUIRE_THROWS_WITH(other_version.expect_version(3, "test file"),
                      "[parkbench] t.bin: unsupported test file version 2 (expected 3)");
  constexpr char kOther[8] = {'P', 'B', 'O', 'T', 'H', 'E', 'R', '\0'};
  ByteReader other_magic(w.bytes(), "t.bin");
  REQUIRE_THROWS_WITH(other_magic.expect_magic(kOther, "another file"),
                      "[parkbench] t.bin: not another file (bad magic)");
}
