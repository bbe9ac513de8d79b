// The single-observation path of BasicPolicyNetwork: the planner calls it once per step, so it
// works on pre-sized buffers and only on the valid points.
#include <cassert>
#include <cmath>
#include <utility>

#include "parkbench/rl/masked_softmax.hpp"
#include "parkbench/rl/policy_network.hpp"

namespace parkbench::rl {

template <class S>
void BasicPolicyNetwork<S>::prepare(BasicActWorkspace<S>& ws) const {
  // Eigen's resize is a no-op when the size is unchanged, so this allocates only once.
  const NetworkConfig& c = config_;
  const int n = c.max_points, e = c.embed_dim;
  ws.points.resize(c.point_dim, n);
  ws.point_hidden.resize(c.point_hidden, n);
  ws.point_embed.resize(e, n);
  ws.key_query.resize(e, c.num_heads);
  ws.pooled.resize(e, c.num_heads);
  ws.ego.resize(c.ego_dim, 1);
  ws.ego_hidden.resize(c.ego_hidden, 1);
  ws.ego_embed.resize(e, 1);
  ws.q.resize(e, 1);
  ws.context.resize(e, 1);
  ws.attention_out.resize(e, 1);
  ws.features.resize(c.feature_dim(), 1);
  ws.normed.resize(c.feature_dim(), 1);
  ws.hidden_a.resize(c.trunk_hidden, 1);
  ws.hidden_b.resize(c.trunk_hidden, 1);
  ws.scores.resize(n);
  ws.weights.resize(n);
  if (ws.ones.size() != n) ws.ones.setOnes(n);
  ws.norm.normalized.resize(c.feature_dim(), 1);
  ws.norm.inv_std.resize(1);
  ws.valid_index.reserve(static_cast<std::size_t>(n));
}

template <class S>
const Mat<S>* BasicPolicyNetwork<S>::features(const Observation& observation,
                                              BasicActWorkspace<S>& ws,
                                              BasicSingleOutput<S>& out) const {
  const NetworkConfig& c = config_;
  const int n = c.max_points, pd = c.point_dim, e = c.embed_dim, heads = c.num_heads;
  const int d = e / heads;
  if (!c.has_points()) {  // MlpPolicy form: the ego features themselves
    out.valid_points = 0;
    for (int k = 0; k < c.ego_dim; ++k)
      ws.features(k, 0) = static_cast<S>(observation.ego[static_cast<std::size_t>(k)]);
    if (!c.layer_norm) return &ws.features;
    norm_.forward(params_, ws.features, ws.norm, ws.normed);
    return &ws.normed;
  }
  // Compact the valid points: padded ones contribute nothing (weight 0), so skipping them is
  // exact and makes the cost proportional to the points actually seen.
  ws.valid_index.clear();
  for (int i = 0; i < n; ++i)
    if (observation.mask[static_cast<std::size_t>(i)] > 0.5f) ws.valid_index.push_back(i);
  const int m = static_cast<int>(ws.valid_index.size());
  out.valid_points = m;
  for (int j = 0; j < m; ++j) {
    const float* point =
        observation.points.data() +
        static_cast<std::ptrdiff_t>(ws.valid_index[static_cast<std::size_t>(j)]) * pd;
    for (int k = 0; k < pd; ++k) ws.points(k, j) = static_cast<S>(point[k]);
  }

  auto point_hidden = ws.point_hidden.leftCols(m);
  auto point_embed = ws.point_embed.leftCols(m);
  const bool relu = c.encoder_activation == Activation::ReLU;
  point_l1_.forward_into(params_, ws.points.data(), pd, m, ws.point_hidden.data(), relu);
  if (!relu) activate(c.encoder_activation, point_hidden);
  point_l2_.forward_into(params_, ws.point_hidden.data(), c.point_hidden, m, ws.point_embed.data(),
                         false);

  for (int k = 0; k < c.ego_dim; ++k)
    ws.ego(k, 0) = static_cast<S>(observation.ego[static_cast<std::size_t>(k)]);
  ego_l1_.forward_into(params_, ws.ego.data(), c.ego_dim, 1, ws.ego_hidden.data(), relu);
  if (!relu) activate(c.encoder_activation, ws.ego_hidden);
  ego_l2_.forward_into(params_, ws.ego_hidden.data(), c.ego_hidden, 1, ws.ego_embed.data(), false);

  // Attention, refactored for one query: q_h . (Wk_h p + bk_h) = (Wk_h^T q_h) . p + const, and
  // the constant cancels in the softmax; sum_n w_n (Wv_h p_n + bv_h) = Wv_h (P w) + bv_h since
  // the weights sum to 1. Same result as forward(), without projecting every point.
  const auto wk = attention_.key().weight(params_);
  const auto wv = attention_.value().weight(params_);
  const auto bv = attention_.value().bias(params_);
  ws.q.noalias() = attention_.query().weight(params_) * ws.ego_embed;
  ws.q += attention_.query().bias(params_);
  const S scale = S(1) / std::sqrt(static_cast<S>(d));
  out.attention.setZero();
  for (int h = 0; h < heads; ++h) {
    auto context = ws.context.middleRows(h * d, d);
    if (m == 0) {
      context.setZero();
      continue;
    }
    ws.key_query.col(h).noalias() = wk.middleRows(h * d, d).transpose() * ws.q.middleRows(h * d, d);
    ws.scores.head(m).noalias() = point_embed.transpose() * ws.key_query.col(h);
    ws.scores.head(m) *= scale;
    masked_softmax(ws.scores.data(), ws.ones.data(), m, ws.weights.data());
    ws.pooled.col(h).noalias() = point_embed * ws.weights.head(m);
    context.noalias() = wv.middleRows(h * d, d) * ws.pooled.col(h);
    context += bv.middleRows(h * d, d);
    for (int j = 0; j < m; ++j)
      out.attention(ws.valid_index[static_cast<std::size_t>(j)], h) = ws.weights(j);
  }
  out.attention_mean = out.attention.rowwise().mean();
  ws.attention_out.noalias() = attention_.output().weight(params_) * ws.context;
  ws.attention_out += attention_.output().bias(params_);

  ws.features.topRows(e) = ws.ego_embed;
  ws.features.bottomRows(e) = ws.attention_out;
  if (!c.layer_norm) return &ws.features;
  norm_.forward(params_, ws.features, ws.norm, ws.normed);
  return &ws.normed;
}

template <class S>
void BasicPolicyNetwork<S>::act(const Observation& observation, BasicActWorkspace<S>& ws,
                                BasicSingleOutput<S>& out) const {
  const NetworkConfig& c = config_;
  const int n = c.max_points, heads = c.num_heads;
  assert(observation.ego.size() == static_cast<std::size_t>(c.ego_dim));
  assert(observation.points.size() == static_cast<std::size_t>(n * c.point_dim));
  assert(observation.mask.size() == static_cast<std::size_t>(n));
  prepare(ws);
  out.logits.resize(c.logits_size());
  out.attention.resize(n, heads);
  out.attention_mean.resize(n);
  const Mat<S>* x = features(observation, ws, out);

  auto run_trunk = [&](const Trunk& trunk) -> const Mat<S>* {
    const Mat<S>* in = x;
    Mat<S>* buffers[2] = {&ws.hidden_a, &ws.hidden_b};
    for (std::size_t i = 0; i < trunk.layers.size(); ++i) {
      Mat<S>& y = *buffers[i % 2];
      const bool relu_trunk = c.trunk_activation == Activation::ReLU;
      trunk.layers[i].forward_into(params_, in->data(), static_cast<int>(in->rows()), 1, y.data(),
                                   relu_trunk);
      if (!relu_trunk) activate(c.trunk_activation, y);
      in = &y;
    }
    return in;
  };
  const Mat<S>* actor_last = run_trunk(actor_);
  actor_head_.forward_into(params_, actor_last->data(), static_cast<int>(actor_last->rows()), 1,
                           out.logits.data(), false);
  const Mat<S>* critic_last = c.shared_trunk ? actor_last : run_trunk(critic_);
  out.value = critic_head_.weight(params_).row(0).transpose().dot(critic_last->col(0)) +
              critic_head_.bias(params_)(0, 0);
}

template void BasicPolicyNetwork<float>::prepare(BasicActWorkspace<float>&) const;
template void BasicPolicyNetwork<double>::prepare(BasicActWorkspace<double>&) const;
template const Mat<float>* BasicPolicyNetwork<float>::features(const Observation&,
                                                               BasicActWorkspace<float>&,
                                                               BasicSingleOutput<float>&) const;
template const Mat<double>* BasicPolicyNetwork<double>::features(const Observation&,
                                                                 BasicActWorkspace<double>&,
                                                                 BasicSingleOutput<double>&) const;
template void BasicPolicyNetwork<float>::act(const Observation&, BasicActWorkspace<float>&,
                                             BasicSingleOutput<float>&) const;
template void BasicPolicyNetwork<double>::act(const Observation&, BasicActWorkspace<double>&,
                                              BasicSingleOutput<double>&) const;

}  // namespace parkbench::rl
