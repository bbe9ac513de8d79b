#include "parkbench/rl/policy_network.hpp"

#include <cmath>
#include <string>
#include <utility>

namespace parkbench::rl {

namespace {
// SB3 ActorCriticPolicy init gains: sqrt(2) for hidden layers, 0.01 for the action head so the
// initial policy is near uniform, 1 for the value head.
const double kHiddenGain = std::sqrt(2.0);
constexpr double kAttentionGain = 1.0;
constexpr double kActorGain = 0.01;
constexpr double kCriticGain = 1.0;
}  // namespace

template <class S>
BasicPolicyNetwork<S>::BasicPolicyNetwork(const NetworkConfig& config, std::uint64_t seed)
    : BasicPolicyNetwork(config, WeightsFollow{}) {
  init(seed);
}

template <class S>
BasicPolicyNetwork<S>::BasicPolicyNetwork(const NetworkConfig& config, WeightsFollow)
    : config_(config) {
  config_.validate();
  const NetworkConfig& c = config_;
  if (c.has_points()) {
    point_l1_ = Linear<S>(params_, c.point_dim, c.point_hidden, "point_encoder.0");
    point_l2_ = Linear<S>(params_, c.point_hidden, c.embed_dim, "point_encoder.1");
    ego_l1_ = Linear<S>(params_, c.ego_dim, c.ego_hidden, "ego_encoder.0");
    ego_l2_ = Linear<S>(params_, c.ego_hidden, c.embed_dim, "ego_encoder.1");
    attention_ = CrossAttention<S>(params_, c.embed_dim, c.num_heads, "attention");
  }
  const int features = c.feature_dim();
  if (c.layer_norm) norm_ = LayerNorm<S>(params_, features, "feature_norm");
  auto build_trunk = [&](Trunk& trunk, const std::string& name) {
    int in = features;
    for (int i = 0; i < c.trunk_layers; ++i) {
      trunk.layers.emplace_back(params_, in, c.trunk_hidden, name + "." + std::to_string(i));
      in = c.trunk_hidden;
    }
    return in;
  };
  const int actor_out = build_trunk(actor_, c.shared_trunk ? "trunk" : "actor_trunk");
  const int critic_out = c.shared_trunk ? actor_out : build_trunk(critic_, "critic_trunk");
  actor_head_ = Linear<S>(params_, actor_out, c.logits_size(), "actor_head");
  critic_head_ = Linear<S>(params_, critic_out, 1, "critic_head");
  params_.values().setZero();
  params_.zero_grad();
}

template <class S>
void BasicPolicyNetwork<S>::init(std::uint64_t seed) {
  Rng rng(seed);
  if (config_.has_points()) {
    point_l1_.init_orthogonal(params_, rng, kHiddenGain);
    point_l2_.init_orthogonal(params_, rng, kHiddenGain);
    ego_l1_.init_orthogonal(params_, rng, kHiddenGain);
    ego_l2_.init_orthogonal(params_, rng, kHiddenGain);
    attention_.init(params_, rng, kAttentionGain);
  }
  if (config_.layer_norm) norm_.init(params_);
  for (const auto& layer : actor_.layers) layer.init_orthogonal(params_, rng, kHiddenGain);
  for (const auto& layer : critic_.layers) layer.init_orthogonal(params_, rng, kHiddenGain);
  actor_head_.init_orthogonal(params_, rng, kActorGain);
  critic_head_.init_orthogonal(params_, rng, kCriticGain);
  params_.zero_grad();
}

template <class S>
void BasicPolicyNetwork<S>::forward_activated(const Linear<S>& layer,
                                              const Eigen::Ref<const Mat<S>>& x, Mat<S>& y,
                                              Activation activation) const {
  if (activation == Activation::ReLU) {
    layer.forward(params_, x, y, true);
  } else {
    layer.forward(params_, x, y);
    activate(activation, y);
  }
}

template <class S>
void BasicPolicyNetwork<S>::forward_trunk(const Trunk& trunk, const Mat<S>& x,
                                          std::vector<Mat<S>>& hidden) const {
  hidden.resize(trunk.layers.size());
  for (std::size_t i = 0; i < trunk.layers.size(); ++i)
    forward_activated(trunk.layers[i], i == 0 ? x : hidden[i - 1], hidden[i],
                      config_.trunk_activation);
}

template <class S>
void BasicPolicyNetwork<S>::forward(const BasicObservationBatch<S>& batch,
                                    BasicForwardCache<S>& cache, BasicNetworkOutput<S>& out) const {
  const NetworkConfig& c = config_;
  const Eigen::Index b = batch.size();
  cache.input.ego = batch.ego;
  cache.input.points = batch.points;
  cache.input.mask = batch.mask;

  if (!c.has_points()) {
    // MlpPolicy form: the trunks read the ego features as they are (SB3's FlattenExtractor).
    if (c.layer_norm)
      norm_.forward(params_, cache.input.ego, cache.norm, cache.trunk_input);
    else
      cache.trunk_input = cache.input.ego;
  } else {
    // Only the valid points go through the encoder: a padded one has attention weight 0, so it
    // changes neither the output nor any gradient.
    cache.segments.assign(cache.input.mask);
    const int n = c.max_points;
    cache.compact_points.resize(c.point_dim, cache.segments.total());
    for (int s = 0; s < cache.segments.samples(); ++s)
      for (int p = cache.segments.offsets[static_cast<std::size_t>(s)];
           p < cache.segments.offsets[static_cast<std::size_t>(s) + 1]; ++p)
        cache.compact_points.col(p) = cache.input.points.col(
            static_cast<Eigen::Index>(s) * n + cache.segments.slots[static_cast<std::size_t>(p)]);
    forward_activated(point_l1_, cache.compact_points, cache.point_hidden, c.encoder_activation);
    point_l2_.forward(params_, cache.point_hidden, cache.point_embed);
    forward_activated(ego_l1_, cache.input.ego, cache.ego_hidden, c.encoder_activation);
    ego_l2_.forward(params_, cache.ego_hidden, cache.ego_embed);

    attention_.forward(params_, cache.ego_embed, cache.point_embed, cache.segments, cache.attention,
                       cache.attention_out);
    cache.features.resize(2 * c.embed_dim, b);
    cache.features.topRows(c.embed_dim) = cache.ego_embed;
    cache.features.bottomRows(c.embed_dim) = cache.attention_out;
    if (c.layer_norm)
      norm_.forward(params_, cache.features, cache.norm, cache.trunk_input);
    else
      cache.trunk_input = cache.features;
  }

  forward_trunk(actor_, cache.trunk_input, cache.actor_hidden);
  const Mat<S>& actor_last =
      cache.actor_hidden.empty() ? cache.trunk_input : cache.actor_hidden.back();
  actor_head_.forward(params_, actor_last, out.logits);
  if (!c.shared_trunk)
    forward_trunk(critic_, cache.trunk_input, cache.critic_hidden);
  else
    cache.critic_hidden.clear();
  const Mat<S>& critic_last = c.shared_trunk                ? actor_last
                              : cache.critic_hidden.empty() ? cache.trunk_input
                                                            : cache.critic_hidden.back();
  out.values.resize(b);
  Eigen::Map<Mat<S>> values(out.values.data(), 1, b);
  values.noalias() = critic_head_.weight(params_) * critic_last;
  values.array() += critic_head_.bias(params_)(0, 0);
}

template <class S>
void BasicPolicyNetwork<S>::backward_trunk(const Trunk& trunk, const Mat<S>& x,
                                           const std::vector<Mat<S>>& hidden, Mat<S>& grad,
                                           Mat<S>& dx) {
  for (std::size_t i = trunk.layers.size(); i-- > 0;) {
    activation_backward(config_.trunk_activation, hidden[i], grad);
    trunk.layers[i].backward(params_, i == 0 ? x : hidden[i - 1], grad, &g_trunk_tmp_);
    std::swap(grad, g_trunk_tmp_);
  }
  std::swap(dx, grad);
}

template <class S>
void BasicPolicyNetwork<S>::backward(const BasicForwardCache<S>& cache, const Mat<S>& dlogits,
                                     const Vec<S>& dvalues, BasicInputGradients<S>* input_grads) {
  const NetworkConfig& c = config_;
  const Mat<S>& actor_last =
      cache.actor_hidden.empty() ? cache.trunk_input : cache.actor_hidden.back();
  const Mat<S>& critic_last = c.shared_trunk                ? actor_last
                              : cache.critic_hidden.empty() ? cache.trunk_input
                                                            : cache.critic_hidden.back();
  g_values_ = dvalues.transpose();
  actor_head_.backward(params_, actor_last, dlogits, &g_actor_);
  critic_head_.backward(params_, critic_last, g_values_, &g_critic_);
  if (c.shared_trunk) {
    g_actor_ += g_critic_;
    backward_trunk(actor_, cache.trunk_input, cache.actor_hidden, g_actor_, g_trunk_in_);
  } else {
    backward_trunk(actor_, cache.trunk_input, cache.actor_hidden, g_actor_, g_trunk_in_);
    backward_trunk(critic_, cache.trunk_input, cache.critic_hidden, g_critic_, g_tmp_);
    g_trunk_in_ += g_tmp_;
  }
  if (c.layer_norm)
    norm_.backward(params_, cache.norm, g_trunk_in_, g_features_);
  else
    std::swap(g_features_, g_trunk_in_);
  if (!c.has_points()) {  // the features are the ego input itself
    if (input_grads) {
      input_grads->ego = g_features_;
      input_grads->points.resize(c.point_dim, 0);
    }
    return;
  }

  g_ego_embed_ = g_features_.topRows(c.embed_dim);
  g_attention_out_ = g_features_.bottomRows(c.embed_dim);
  attention_.backward(params_, cache.ego_embed, cache.point_embed, cache.segments, cache.attention,
                      g_attention_out_, attention_scratch_, g_tmp_, g_point_embed_);
  g_ego_embed_ += g_tmp_;

  ego_l2_.backward(params_, cache.ego_hidden, g_ego_embed_, &g_hidden_);
  activation_backward(c.encoder_activation, cache.ego_hidden, g_hidden_);
  ego_l1_.backward(params_, cache.input.ego, g_hidden_, input_grads ? &input_grads->ego : nullptr);
  point_l2_.backward(params_, cache.point_hidden, g_point_embed_, &g_hidden_);
  activation_backward(c.encoder_activation, cache.point_hidden, g_hidden_);
  point_l1_.backward(params_, cache.compact_points, g_hidden_,
                     input_grads ? &g_compact_points_ : nullptr);
  if (input_grads) {  // padded points: exactly zero
    const PointSegments& segments = cache.segments;
    const int n = c.max_points;
    input_grads->points.setZero(c.point_dim, static_cast<Eigen::Index>(n) * segments.samples());
    for (int s = 0; s < segments.samples(); ++s)
      for (int p = segments.offsets[static_cast<std::size_t>(s)];
           p < segments.offsets[static_cast<std::size_t>(s) + 1]; ++p)
        input_grads->points.col(static_cast<Eigen::Index>(s) * n +
                                segments.slots[static_cast<std::size_t>(p)]) =
            g_compact_points_.col(p);
  }
}

template class BasicPolicyNetwork<float>;
template class BasicPolicyNetwork<double>;

}  // namespace parkbench::rl
