#pragma once
// The actor-critic policy network of the paper (section 3.2 feature extractor + SB3 PPO heads):
//   points --(point MLP, shared over points)--> P (E x N)
//   ego    --(ego MLP)--> e (E)
//   attention(query e, keys/values P, mask) --> c (E)
//   f = [e; c] (2E) [--LayerNorm]
//   actor trunk(f) --> logits (action_heads * action_choices), head-major
//   critic trunk(f) --> value (1)
// Batches are one sample per column. See docs/network.md for sizes and initialisation.
#include <vector>

#include "parkbench/env/environment.hpp"
#include "parkbench/rl/cross_attention.hpp"
#include "parkbench/rl/layer_norm.hpp"
#include "parkbench/rl/linear.hpp"
#include "parkbench/rl/network_config.hpp"
#include "parkbench/rl/observation_batch.hpp"

namespace parkbench::rl {

//! Batched outputs.
template <class S>
struct BasicNetworkOutput {
  Mat<S> logits;  //!< (action_heads*action_choices) x B; head j's logits are rows [j*C, j*C+C)
  Vec<S> values;  //!< B state values
};

//! Everything backward needs from one forward call (inputs are copied in, so the batch may be
//! reused). Reuse one cache across calls to avoid allocation.
template <class S>
struct BasicForwardCache {
  BasicObservationBatch<S> input;
  PointSegments segments;  //!< the valid points of each sample (the point encoder sees only them)
  Mat<S> compact_points;   //!< point_dim x segments.total(): the valid points, sample by sample
  Mat<S> point_hidden, point_embed;  //!< point encoder on compact_points: hidden, embedding
  Mat<S> ego_hidden, ego_embed;
  CrossAttentionCache<S> attention;
  Mat<S> attention_out;  //!< E x B
  Mat<S> features;       //!< 2E x B, [ego_embed; attention_out]
  LayerNormCache<S> norm;
  Mat<S> trunk_input;                 //!< features, or LayerNorm(features)
  std::vector<Mat<S>> actor_hidden;   //!< post-activation outputs of the actor trunk layers
  std::vector<Mat<S>> critic_hidden;  //!< empty when the trunk is shared
};

//! Gradients with respect to the network inputs (for tests and saliency).
template <class S>
struct BasicInputGradients {
  Mat<S> ego;     //!< ego_dim x B
  Mat<S> points;  //!< point_dim x (N*B)
};

//! Result of the single-observation path.
template <class S>
struct BasicSingleOutput {
  Vec<S> logits;  //!< action_heads*action_choices
  S value{0};
  Mat<S> attention;       //!< max_points x num_heads, aligned with the observation's points
  Vec<S> attention_mean;  //!< max_points, mean over heads (0 for padded points)
  int valid_points{0};
};

//! Pre-sized scratch for act(): after the first call with a given config, act() allocates
//! nothing. One workspace per thread.
template <class S>
struct BasicActWorkspace {
  Mat<S> points, point_hidden, point_embed;  //!< compacted valid points only (first m columns)
  Mat<S> key_query, pooled;                  //!< E x H: Wk_h^T q_h and P w_h per head
  Mat<S> ego, ego_hidden, ego_embed, q, context, attention_out, features, normed;
  Mat<S> hidden_a, hidden_b;
  Vec<S> scores, weights, ones;
  LayerNormCache<S> norm;
  std::vector<int> valid_index;
};

//! Tag: build a network's layers without drawing its initial weights, for a caller that sets
//! every parameter next (a saved network being read back).
struct WeightsFollow {};

template <class S>
class BasicPolicyNetwork {
public:
  //! Validates `config` (throws parkbench::Error), builds the layers and initialises them from
  //! `seed` (orthogonal, SB3 gains: sqrt(2) hidden, 1 attention, 0.01 actor head, 1 value head).
  explicit BasicPolicyNetwork(const NetworkConfig& config, std::uint64_t seed = 0);
  //! The same layers with every parameter 0 and no random draw: the orthogonal initialisation
  //! (QR decompositions) is half the cost of loading a policy, and its values would be replaced.
  BasicPolicyNetwork(const NetworkConfig& config, WeightsFollow);

  const NetworkConfig& config() const { return config_; }
  //! Re-initialises every parameter from `seed` (deterministic).
  void init(std::uint64_t seed);

  // Flat views for the optimiser, clipping and checkpoints.
  int num_parameters() const { return params_.size(); }
  Vec<S>& parameters() { return params_.values(); }
  const Vec<S>& parameters() const { return params_.values(); }
  Vec<S>& gradients() { return params_.gradients(); }
  const Vec<S>& gradients() const { return params_.gradients(); }
  const std::vector<ParameterBlock>& parameter_blocks() const { return params_.blocks(); }
  void zero_grad() { params_.zero_grad(); }

  //! Batched forward. Never throws; allocates only when the batch size grows.
  void forward(const BasicObservationBatch<S>& batch, BasicForwardCache<S>& cache,
               BasicNetworkOutput<S>& out) const;
  //! Accumulates d(loss)/d(parameters) into gradients() given d(loss)/d(logits) (same shape as
  //! out.logits) and d(loss)/d(values) (B). If `input_grads` is not null, also writes
  //! d(loss)/d(inputs). Uses internal scratch: not thread-safe on one network.
  void backward(const BasicForwardCache<S>& cache, const Mat<S>& dlogits, const Vec<S>& dvalues,
                BasicInputGradients<S>* input_grads = nullptr);

  //! Single-observation forward for the planner hot path: no allocation after the first call
  //! with `ws`, never throws (observation sizes must match the config; asserted). Masked points
  //! are skipped, so it costs O(valid points). Matches forward() up to float rounding.
  void act(const Observation& observation, BasicActWorkspace<S>& ws,
           BasicSingleOutput<S>& out) const;
  //! Same with a workspace owned by the network (not thread-safe).
  void act(const Observation& observation, BasicSingleOutput<S>& out) {
    act(observation, workspace_, out);
  }

private:
  struct Trunk {
    std::vector<Linear<S>> layers;
  };
  void forward_trunk(const Trunk& trunk, const Mat<S>& x, std::vector<Mat<S>>& hidden) const;
  //! y = f(layer(x)); ReLU is fused into the layer's kernel.
  void forward_activated(const Linear<S>& layer, const Eigen::Ref<const Mat<S>>& x, Mat<S>& y,
                         Activation activation) const;
  //! `grad` holds d/d(last output) on entry; dx receives d/d(x).
  void backward_trunk(const Trunk& trunk, const Mat<S>& x, const std::vector<Mat<S>>& hidden,
                      Mat<S>& grad, Mat<S>& dx);
  void prepare(BasicActWorkspace<S>& ws) const;
  //! act()'s feature extractor: writes the trunk input into `ws` and returns it.
  const Mat<S>* features(const Observation& observation, BasicActWorkspace<S>& ws,
                         BasicSingleOutput<S>& out) const;

  NetworkConfig config_;
  Parameters<S> params_;
  Linear<S> point_l1_, point_l2_, ego_l1_, ego_l2_;
  CrossAttention<S> attention_;
  LayerNorm<S> norm_;
  Trunk actor_, critic_;
  Linear<S> actor_head_, critic_head_;
  BasicActWorkspace<S> workspace_;
  // Backward scratch.
  CrossAttentionScratch<S> attention_scratch_;
  Mat<S> g_logits_, g_values_, g_actor_, g_critic_, g_trunk_in_, g_features_, g_ego_embed_,
      g_attention_out_, g_point_embed_, g_hidden_, g_tmp_, g_trunk_tmp_, g_compact_points_;
};

using PolicyNetwork = BasicPolicyNetwork<float>;
using ForwardCache = BasicForwardCache<float>;
using NetworkOutput = BasicNetworkOutput<float>;
using SingleOutput = BasicSingleOutput<float>;
using ActWorkspace = BasicActWorkspace<float>;
using InputGradients = BasicInputGradients<float>;

extern template class BasicPolicyNetwork<float>;
extern template class BasicPolicyNetwork<double>;

}  // namespace parkbench::rl
