#pragma once
// The network the training tests use: they need a network that trains, not a good one, and a
// small one keeps each update to milliseconds.
#include "parkbench/rl/network_config.hpp"

namespace parkbench::test {

//! NetworkConfig's defaults with 16-wide encoders and embedding and a 32-wide trunk.
inline rl::NetworkConfig small_network() {
  rl::NetworkConfig n;
  n.embed_dim = 16;
  n.point_hidden = 16;
  n.ego_hidden = 16;
  n.trunk_hidden = 32;
  return n;
}

}  // namespace parkbench::test
