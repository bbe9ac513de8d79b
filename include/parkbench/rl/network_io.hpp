#pragma once
// Saving and loading the policy network's parameters: a compact little-endian binary blob
//   magic "PBNET\0\0\0" | u32 version | NetworkConfig fields (i32 each) | u64 count |
//   u64 FNV-1a-64 of the float payload | count float32
// The trainer's full checkpoint (optimiser, RNG, curriculum) embeds these bytes.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "parkbench/core/hash.hpp"  // fnv1a: the blobs' checksum
#include "parkbench/rl/policy_network.hpp"

namespace parkbench::rl {

//! The parameters a network of `config` has, counted without building it: a blob's header is
//! checked against this and against the blob's bytes before anything is allocated (a forged
//! header within NetworkConfig::validate()'s limits could ask for gigabytes).
std::uint64_t parameter_count(const NetworkConfig& config);

std::string serialize_network(const PolicyNetwork& network);
//! Reads the config stored in a blob (validating magic, version, the parameter count against
//! the config and the payload's size, not the payload itself).
NetworkConfig read_network_config(std::string_view bytes, const std::string& context = "network");
//! Builds a network from a blob. Throws parkbench::Error naming `context` on bad magic,
//! version, truncation, trailing bytes, checksum or parameter-count mismatch.
PolicyNetwork deserialize_network(std::string_view bytes, const std::string& context = "network");
//! Loads parameters into an existing network; additionally throws if the blob's config differs.
void load_parameters(PolicyNetwork& network, std::string_view bytes,
                     const std::string& context = "network");

//! File versions (atomic write via io::write_file_atomically; errors name the path).
void save_network(const std::filesystem::path& path, const PolicyNetwork& network);
PolicyNetwork load_network(const std::filesystem::path& path);

}  // namespace parkbench::rl
