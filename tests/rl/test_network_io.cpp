// Saving and loading network parameters: bit-exact round trips and clear errors on bad input.
#include <catch2/catch.hpp>
#include <filesystem>

#include "parkbench/core/error.hpp"
#include "parkbench/io/atomic_file.hpp"
#include "parkbench/rl/network_io.hpp"

using namespace parkbench;
using namespace parkbench::rl;

namespace {
NetworkConfig odd_config() {
  NetworkConfig c;
  c.max_points = 16;
  c.action_heads = 1;
  c.layer_norm = true;
  c.trunk_activation = Activation::ReLU;
  return c;
}
}  // namespace

TEST_CASE("network blobs round-trip bit-exactly with their config", "[nn][io]") {
  PolicyNetwork net(odd_config(), 99);
  net.parameters()(3) = -0.0f;  // sign of zero and odd values survive
  net.parameters()(4) = 1e-38f;
  const std::string blob = serialize_network(net);
  CHECK(read_network_config(blob) == odd_config());
  const PolicyNetwork copy = deserialize_network(blob);
  CHECK(copy.config() == net.config());
  REQUIRE(copy.num_parameters() == net.num_parameters());
  CHECK(std::memcmp(copy.parameters().data(), net.parameters().data(),
                    sizeof(float) * static_cast<std::size_t>(net.num_parameters())) == 0);
  CHECK(serialize_network(copy) == blob);

  PolicyNetwork target(odd_config(), 1);
  load_parameters(target, blob);
  CHECK(target.parameters() == net.parameters());
}

TEST_CASE("a network built for the weights to follow has the seeded layout, all zeros",
          "[nn][io]") {
  // deserialize_network builds it so, then the file sets every parameter: a read-back network
  // must act exactly as the saved one (the round trip above), and nothing of a draw may remain.
  const PolicyNetwork seeded(odd_config(), 7);
  const PolicyNetwork empty(odd_config(), WeightsFollow{});
  REQUIRE(empty.num_parameters() == seeded.num_parameters());
  CHECK(empty.parameters().isZero(0.0f));
  CHECK_FALSE(seeded.parameters().isZero(0.0f));
  CHECK(empty.config() == seeded.config());
}

TEST_CASE("network files are written atomically and read back", "[nn][io]") {
  const auto dir = std::filesystem::temp_directory_path() / "parkbench_test_network_io";
  std::filesystem::create_directories(dir);
  const auto path = dir / "policy.pbnet";
  PolicyNetwork net(NetworkConfig{}, 5);
  save_network(path, net);
  const PolicyNetwork loaded = load_network(path);
  CHECK(loaded.parameters() == net.parameters());
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    CHECK(entry.path().filename() == "policy.pbnet");  // no temp file left behind
  REQUIRE_THROWS_WITH(load_network(dir / "missing.pbnet"), Catch::Contains("missing.pbnet"));
  std::string bytes = io::read_file(path);
  io::write_file_atomically(path, bytes.substr(0, bytes.size() / 2));
  REQUIRE_THROWS_WITH(load_network(path),
                      Catch::Contains(path.string()) && Catch::Contains("truncated"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("corrupt, truncated or mismatched network blobs throw", "[nn][io]") {
  PolicyNetwork net(odd_config(), 3);
  const std::string blob = serialize_network(net);
  std::string corrupt = blob;
  corrupt[corrupt.size() - 2] ^= 0x01;
  REQUIRE_THROWS_WITH(deserialize_network(corrupt, "a.pbnet"),
                      Catch::Contains("a.pbnet") && Catch::Contains("checksum"));
  REQUIRE_THROWS_WITH(deserialize_network(blob.substr(0, 5)), Catch::Contains("truncated"));
  REQUIRE_THROWS_WITH(deserialize_network(blob.substr(0, 40)), Catch::Contains("truncated"));
  REQUIRE_THROWS_WITH(deserialize_network(blob.substr(0, blob.size() - 4)),
                      Catch::Contains("truncated"));
  REQUIRE_THROWS_WITH(deserialize_network(blob + "zz"), Catch::Contains("trailing bytes"));
  REQUIRE_THROWS_WITH(deserialize_network("not a network at all"), Catch::Contains("bad magic"));
  std::string version = blob;
  version[8] = 7;
  REQUIRE_THROWS_WITH(deserialize_network(version), Catch::Contains("version 7"));
  std::string heads = blob;
  heads[12 + 4 * 4] = 3;  // num_heads = 3 does not divide embed_dim = 32
  REQUIRE_THROWS_WITH(
      deserialize_network(heads),
      Catch::Contains("invalid stored network config") && Catch::Contains("num_heads = 3"));

  PolicyNetwork other(NetworkConfig{}, 3);
  const Vec<float> before = other.parameters();
  REQUIRE_THROWS_WITH(load_parameters(other, blob, "b.pbnet"),
                      Catch::Contains("b.pbnet") && Catch::Contains("architecture differs"));
  CHECK(other.parameters() == before);
}
