// A forged network blob: its header (valid checksum, a config within NetworkConfig::validate()'s
// limits) asks for a far larger network than the bytes it holds. The network used to be built,
// gigabytes for a 4096-wide trunk, before its parameter count was compared with the file; now
// the header's count is checked against the config and the bytes first (rl/network_io.hpp).
#include <catch2/catch.hpp>
#include <cstring>

#include "parkbench/core/error.hpp"
#include "parkbench/rl/network_io.hpp"
#include "rl_test_network.hpp"

using namespace parkbench;
using namespace parkbench::rl;

namespace {

//! `blob` with the stored trunk width and depth replaced (the payload and its checksum kept).
std::string forge_trunk(std::string blob, std::int32_t hidden, std::int32_t layers) {
  // magic (8) | version (4) | config fields (i32): trunk_hidden is the 8th, trunk_layers the 9th.
  constexpr std::size_t kFields = 12;
  std::memcpy(blob.data() + kFields + 7 * 4, &hidden, 4);
  std::memcpy(blob.data() + kFields + 8 * 4, &layers, 4);
  return blob;
}

}  // namespace

TEST_CASE("parameter_count counts what PolicyNetwork builds", "[nn][io][reliability]") {
  std::vector<NetworkConfig> configs{NetworkConfig{}, test::small_network()};
  NetworkConfig shared = test::small_network();
  shared.shared_trunk = true;
  shared.layer_norm = true;
  shared.trunk_layers = 3;
  configs.push_back(shared);
  NetworkConfig mlp = test::small_network();
  mlp.max_points = 0;
  mlp.trunk_layers = 1;
  configs.push_back(mlp);
  NetworkConfig no_trunk = test::small_network();
  no_trunk.trunk_layers = 0;
  configs.push_back(no_trunk);
  for (const NetworkConfig& c : configs)
    CHECK(parameter_count(c) == static_cast<std::uint64_t>(PolicyNetwork(c).num_parameters()));
  // The forged header of the probe: 4096 wide, 64 layers, two trunks: 2.1e9 parameters (8.6 GB),
  // past the range of int.
  NetworkConfig huge;
  huge.trunk_hidden = 4096;
  huge.trunk_layers = 64;
  REQUIRE_NOTHROW(huge.validate());
  CHECK(parameter_count(huge) > 2'000'000'000ULL);
}

TEST_CASE("A forged network header is refused before the network is built",
          "[nn][io][reliability]") {
  const std::string blob = serialize_network(PolicyNetwork(test::small_network(), 3));
  for (const auto& [hidden, layers] : {std::pair{1024, 4}, {4096, 64}, {4096, 8}}) {
    INFO("trunk " << hidden << " x " << layers);
    const std::string forged = forge_trunk(blob, hidden, layers);
    REQUIRE_THROWS_WITH(
        read_network_config(forged, "forged.pbnet"),
        Catch::Contains("forged.pbnet") && Catch::Contains("parameters, its network config has"));
    if (hidden == 1024)  // the old code built this one (6 M parameters) before refusing it
      REQUIRE_THROWS_WITH(deserialize_network(forged, "forged.pbnet"),
                          Catch::Contains("its network config has"));
  }
  // A blob cut short or padded is named as such before anything is built.
  REQUIRE_THROWS_WITH(read_network_config(blob.substr(0, blob.size() - 8)),
                      Catch::Contains("truncated"));
  REQUIRE_THROWS_WITH(read_network_config(blob + "pad!"), Catch::Contains("trailing bytes"));
}
