#pragma once
// Architecture of the actor-critic policy network (docs/network.md draws it).
#include "parkbench/rl/activation.hpp"

namespace parkbench::rl {

struct NetworkConfig {
  int ego_dim{6};  //!< ego features (Observation::ego)
  //! N obstacle points (Observation::mask size). 0: an environment without points (classic
  //! control); the network is then SB3's MlpPolicy, the ego features feeding the trunks
  //! directly, with no encoders and no attention (the fields of those are unused).
  int max_points{64};
  int point_dim{2};          //!< features per point (x, y in the normalised ego frame)
  int embed_dim{32};         //!< E, width of the point/ego embeddings and of the attention
  int num_heads{2};          //!< H attention heads; E % H == 0
  int point_hidden{32};      //!< hidden width of the point encoder MLP
  int ego_hidden{32};        //!< hidden width of the ego encoder MLP
  int trunk_hidden{64};      //!< width of each actor / critic trunk layer (SB3: 64)
  int trunk_layers{2};       //!< layers per trunk (SB3 MlpPolicy: pi=[64,64], vf=[64,64])
  int action_heads{4};       //!< MultiDiscrete heads: h = 4 with action chunking (paper), 1 without
  int action_choices{8};     //!< choices per head (primitives)
  bool shared_trunk{false};  //!< one trunk for actor and critic (false: separate, as SB3)
  bool layer_norm{false};    //!< LayerNorm on the [ego, attention] features before the trunks
  Activation encoder_activation{Activation::ReLU};  //!< hidden layers of the encoders
  Activation trunk_activation{Activation::Tanh};    //!< trunk layers (SB3 default tanh)

  template <class Self, class Visitor>
  static void fields(Self& self, Visitor& v) {
    v.field("ego_dim", self.ego_dim);
    v.field("max_points", self.max_points);
    v.field("point_dim", self.point_dim);
    v.field("embed_dim", self.embed_dim);
    v.field("num_heads", self.num_heads);
    v.field("point_hidden", self.point_hidden);
    v.field("ego_hidden", self.ego_hidden);
    v.field("trunk_hidden", self.trunk_hidden);
    v.field("trunk_layers", self.trunk_layers);
    v.field("action_heads", self.action_heads);
    v.field("action_choices", self.action_choices);
    v.field("shared_trunk", self.shared_trunk);
    v.field("layer_norm", self.layer_norm);
    v.choice("encoder_activation", self.encoder_activation, kActivationNames);
    v.choice("trunk_activation", self.trunk_activation, kActivationNames);
  }

  int logits_size() const { return action_heads * action_choices; }
  //! The cross-attention feature extractor is built (max_points > 0), else the MLP form.
  bool has_points() const { return max_points > 0; }
  //! Width of the features the trunks read: [ego embedding; attention], or the raw ego features.
  int feature_dim() const { return has_points() ? 2 * embed_dim : ego_dim; }
  //! Throws parkbench::Error naming the field and value (e.g. "NetworkConfig.num_heads = 3").
  void validate() const;
};

bool operator==(const NetworkConfig& a, const NetworkConfig& b);
inline bool operator!=(const NetworkConfig& a, const NetworkConfig& b) { return !(a == b); }

}  // namespace parkbench::rl
