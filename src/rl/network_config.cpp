#include "parkbench/rl/network_config.hpp"

#include <string>

#include "parkbench/core/error.hpp"

namespace parkbench::rl {

namespace {
// Sizes past these are typos or hostile files, not networks: a width of 1e9 would allocate
// terabytes (docs/reliability.md, "Bounded resources").
constexpr int kMaxWidth = 4096, kMaxTrunkLayers = 64, kMaxActionHeads = 64, kMaxPoints = 4096;
void require_positive(const char* field, int value, int max = kMaxWidth) {
  if (value <= 0)
    throw Error(detail::field_message("NetworkConfig", field, value, "must be positive"));
  if (value > max)
    throw Error(
        detail::field_message("NetworkConfig", field, value, "must be <= " + std::to_string(max)));
}
void require_activation(const char* field, Activation a) {
  if (a != Activation::Tanh && a != Activation::ReLU)
    throw Error(detail::field_message("NetworkConfig", field, static_cast<int>(a),
                                      "unknown activation (tanh or relu)"));
}
}  // namespace

void NetworkConfig::validate() const {
  require_positive("ego_dim", ego_dim);
  if (max_points < 0 || max_points > kMaxPoints)
    throw Error(detail::field_message("NetworkConfig", "max_points", max_points,
                                      "must be in [0, " + std::to_string(kMaxPoints) +
                                          "] (0: no points, an MLP on the ego features)"));
  require_positive("point_dim", point_dim);
  require_positive("embed_dim", embed_dim);
  require_positive("num_heads", num_heads);
  require_positive("point_hidden", point_hidden);
  require_positive("ego_hidden", ego_hidden);
  require_positive("trunk_hidden", trunk_hidden);
  require_positive("action_heads", action_heads, kMaxActionHeads);
  require_positive("action_choices", action_choices, kMaxActionHeads);
  if (trunk_layers < 0 || trunk_layers > kMaxTrunkLayers)
    throw Error(detail::field_message("NetworkConfig", "trunk_layers", trunk_layers,
                                      "must be in [0, " + std::to_string(kMaxTrunkLayers) + "]"));
  if (embed_dim % num_heads != 0)
    throw Error(detail::field_message("NetworkConfig", "num_heads", num_heads,
                                      "must divide embed_dim = " + std::to_string(embed_dim)));
  require_activation("encoder_activation", encoder_activation);
  require_activation("trunk_activation", trunk_activation);
}

bool operator==(const NetworkConfig& a, const NetworkConfig& b) {
  return a.ego_dim == b.ego_dim && a.max_points == b.max_points && a.point_dim == b.point_dim &&
         a.embed_dim == b.embed_dim && a.num_heads == b.num_heads &&
         a.point_hidden == b.point_hidden && a.ego_hidden == b.ego_hidden &&
         a.trunk_hidden == b.trunk_hidden && a.trunk_layers == b.trunk_layers &&
         a.action_heads == b.action_heads && a.action_choices == b.action_choices &&
         a.shared_trunk == b.shared_trunk && a.layer_norm == b.layer_norm &&
         a.encoder_activation == b.encoder_activation && a.trunk_activation == b.trunk_activation;
}

}  // namespace parkbench::rl
