#include "parkbench/rl/cross_attention.hpp"

#include <cassert>
#include <cmath>

#include "parkbench/rl/masked_softmax.hpp"

namespace parkbench::rl {

template <class S>
CrossAttention<S>::CrossAttention(Parameters<S>& params, int embed_dim, int num_heads,
                                  const std::string& name)
    : embed_dim_(embed_dim),
      num_heads_(num_heads),
      wq_(params, embed_dim, embed_dim, name + ".q"),
      wk_(params, embed_dim, embed_dim, name + ".k"),
      wv_(params, embed_dim, embed_dim, name + ".v"),
      wo_(params, embed_dim, embed_dim, name + ".out") {
  assert(num_heads > 0 && embed_dim % num_heads == 0);
}

template <class S>
void CrossAttention<S>::init(Parameters<S>& params, Rng& rng, double gain) const {
  wq_.init_orthogonal(params, rng, gain);
  wk_.init_orthogonal(params, rng, gain);
  wv_.init_orthogonal(params, rng, gain);
  wo_.init_orthogonal(params, rng, gain);
}

namespace {
//! Softmax of m scores in place (all valid): masked_softmax with every mask entry set.
template <class S>
void softmax_in_place(S* w, int m) {
  S max_score = w[0];
  for (int i = 1; i < m; ++i) max_score = w[i] > max_score ? w[i] : max_score;
  S sum = 0;
  for (int i = 0; i < m; ++i) {
    w[i] = std::exp(w[i] - max_score);
    sum += w[i];
  }
  const S inv = S(1) / sum;  // sum >= 1: the max term is exp(0)
  for (int i = 0; i < m; ++i) w[i] *= inv;
}
}  // namespace

template <class S>
void CrossAttention<S>::forward(const Parameters<S>& params,
                                const Eigen::Ref<const Mat<S>>& query_in,
                                const Eigen::Ref<const Mat<S>>& keys_in,
                                const Eigen::Ref<const Mat<S>>& mask, CrossAttentionCache<S>& cache,
                                Mat<S>& out) const {
  cache.segments.assign(mask);
  const int n = cache.segments.max_points;
  cache.compact_keys.resize(embed_dim_, cache.segments.total());
  for (int b = 0; b < cache.segments.samples(); ++b)
    for (int p = cache.segments.offsets[static_cast<std::size_t>(b)];
         p < cache.segments.offsets[static_cast<std::size_t>(b) + 1]; ++p)
      cache.compact_keys.col(p) = keys_in.col(static_cast<Eigen::Index>(b) * n +
                                              cache.segments.slots[static_cast<std::size_t>(p)]);
  forward(params, query_in, cache.compact_keys, cache.segments, cache, out);
}

template <class S>
void CrossAttention<S>::backward(Parameters<S>& params, const Eigen::Ref<const Mat<S>>& query_in,
                                 const Eigen::Ref<const Mat<S>>&,
                                 const CrossAttentionCache<S>& cache,
                                 const Eigen::Ref<const Mat<S>>& dout,
                                 CrossAttentionScratch<S>& scratch, Mat<S>& dquery_in,
                                 Mat<S>& dkeys_in) const {
  const PointSegments& segments = cache.segments;
  backward(params, query_in, cache.compact_keys, segments, cache, dout, scratch, dquery_in,
           scratch.dkeys);
  const int n = segments.max_points;
  dkeys_in.setZero(embed_dim_, static_cast<Eigen::Index>(n) * segments.samples());
  for (int b = 0; b < segments.samples(); ++b)
    for (int p = segments.offsets[static_cast<std::size_t>(b)];
         p < segments.offsets[static_cast<std::size_t>(b) + 1]; ++p)
      dkeys_in.col(static_cast<Eigen::Index>(b) * n + segments.slots[static_cast<std::size_t>(p)]) =
          scratch.dkeys.col(p);
}

template <class S>
void CrossAttention<S>::forward(const Parameters<S>& params,
                                const Eigen::Ref<const Mat<S>>& query_in,
                                const Eigen::Ref<const Mat<S>>& keys, const PointSegments& segments,
                                CrossAttentionCache<S>& cache, Mat<S>& out) const {
  const int batch = static_cast<int>(query_in.cols());
  assert(segments.samples() == batch && keys.cols() == segments.total());
  const int n = segments.max_points;
  const int heads = num_heads_, d = embed_dim_ / num_heads_;
  const S scale = S(1) / std::sqrt(static_cast<S>(d));
  const auto wk = wk_.weight(params);
  const auto wv = wv_.weight(params);
  const auto bv = wv_.bias(params);
  wq_.forward(params, query_in, cache.q);
  cache.key_query.resize(embed_dim_, heads * batch);
  cache.pooled.resize(embed_dim_, heads * batch);
  cache.weight_sums.resize(heads, batch);
  cache.weights.setZero(n, batch * heads);
  cache.context.resize(embed_dim_, batch);
  for (int h = 0; h < heads; ++h)
    cache.key_query.middleCols(h * batch, batch).noalias() =
        wk.middleRows(h * d, d).transpose() * cache.q.middleRows(h * d, d);
  for (int b = 0; b < batch; ++b) {
    const int begin = segments.offsets[static_cast<std::size_t>(b)];
    const int m = segments.offsets[static_cast<std::size_t>(b) + 1] - begin;
    const int* slots = segments.slots.data() + begin;
    const auto points = keys.middleCols(begin, m);
    for (int h = 0; h < heads; ++h) {
      auto pooled = cache.pooled.col(h * batch + b);
      if (m == 0) {  // no valid point: zero weights, zero context
        pooled.setZero();
        cache.weight_sums(h, b) = S(0);
        continue;
      }
      // Scores, then weights, in the first m entries of the weight column; then each weight is
      // moved to its point's slot (slots increase and slots[p] >= p, so from the back).
      S* w = cache.weights.col(b * heads + h).data();
      Eigen::Map<Vec<S>> compact(w, m);
      compact.noalias() = points.transpose() * cache.key_query.col(h * batch + b);
      compact *= scale;
      softmax_in_place(w, m);
      pooled.noalias() = points * compact;
      cache.weight_sums(h, b) = compact.sum();
      for (int p = m - 1; p >= 0; --p) {
        const S v = w[p];
        w[p] = S(0);
        w[slots[p]] = v;
      }
    }
  }
  for (int h = 0; h < heads; ++h) {
    auto context = cache.context.middleRows(h * d, d);
    context.noalias() = wv.middleRows(h * d, d) * cache.pooled.middleCols(h * batch, batch);
    context.noalias() += bv.middleRows(h * d, d) * cache.weight_sums.row(h);
  }
  wo_.forward(params, cache.context, out);
}

template <class S>
void CrossAttention<S>::backward(Parameters<S>& params, const Eigen::Ref<const Mat<S>>& query_in,
                                 const Eigen::Ref<const Mat<S>>& keys,
                                 const PointSegments& segments, const CrossAttentionCache<S>& cache,
                                 const Eigen::Ref<const Mat<S>>& dout,
                                 CrossAttentionScratch<S>& scratch, Mat<S>& dquery_in,
                                 Mat<S>& dkeys) const {
  const int batch = static_cast<int>(query_in.cols());
  const int n = segments.max_points;
  const int heads = num_heads_, d = embed_dim_ / num_heads_, e = embed_dim_;
  const S scale = S(1) / std::sqrt(static_cast<S>(d));
  const auto wk = wk_.weight(params);
  const auto wv = wv_.weight(params);
  auto grad_wk = params.gradient(wk_.weight_offset(), e, e);
  auto grad_wv = params.gradient(wv_.weight_offset(), e, e);
  auto grad_bv = params.gradient(wv_.bias_offset(), e, 1);

  wo_.backward(params, cache.context, dout, &scratch.dcontext);
  scratch.dpooled.resize(e, heads * batch);
  scratch.dkey_query.resize(e, heads * batch);
  scratch.dq.resize(e, batch);
  scratch.dweights.resize(n);
  scratch.dscores.resize(n);
  scratch.compact_weights.resize(n);
  dkeys.resize(e, segments.total());
  scratch.outer_left.resize(e, 2 * heads);
  scratch.outer_right.resize(2 * heads, n);

  // context_h = Wv_h pooled_h + bv_h sums_h^T.
  for (int h = 0; h < heads; ++h) {
    const auto dcontext = scratch.dcontext.middleRows(h * d, d);
    grad_wv.middleRows(h * d, d).noalias() +=
        dcontext * cache.pooled.middleCols(h * batch, batch).transpose();
    grad_bv.middleRows(h * d, d).noalias() += dcontext * cache.weight_sums.row(h).transpose();
    scratch.dpooled.middleCols(h * batch, batch).noalias() =
        wv.middleRows(h * d, d).transpose() * dcontext;
  }
  for (int b = 0; b < batch; ++b) {
    const int begin = segments.offsets[static_cast<std::size_t>(b)];
    const int m = segments.offsets[static_cast<std::size_t>(b) + 1] - begin;
    const int* slots = segments.slots.data() + begin;
    if (m == 0) {  // zero weights: nothing flows back to the key-query products
      for (int h = 0; h < heads; ++h) scratch.dkey_query.col(h * batch + b).setZero();
      continue;
    }
    const auto points = keys.middleCols(begin, m);
    auto dpoints = dkeys.middleCols(begin, m);
    auto w = scratch.compact_weights.head(m);
    auto dweights = scratch.dweights.head(m);
    auto dscores = scratch.dscores.head(m);
    for (int h = 0; h < heads; ++h) {
      const auto weights = cache.weights.col(b * heads + h);
      for (int p = 0; p < m; ++p) w(p) = weights(slots[p]);
      const auto dpooled = scratch.dpooled.col(h * batch + b);
      // pooled = P w.
      dweights.noalias() = points.transpose() * dpooled;
      // (The weight sum's own gradient is zero: it is constant, 1 or 0.)
      masked_softmax_backward(w.data(), dweights.data(), m, dscores.data());
      // scores = scale P^T key_query.
      scratch.dkey_query.col(h * batch + b).noalias() = (points * dscores) * scale;
      // dP gets the rank-1 terms dpooled w^T and (scale kq) ds^T of every head; they are
      // collected and applied as one E x 2H x m product, which writes dP once.
      scratch.outer_left.col(2 * h) = dpooled;
      scratch.outer_left.col(2 * h + 1) = scale * cache.key_query.col(h * batch + b);
      scratch.outer_right.row(2 * h).head(m) = w.transpose();
      scratch.outer_right.row(2 * h + 1).head(m) = dscores.transpose();
    }
    const S* left = scratch.outer_left.data();
    const int terms = 2 * heads;
    for (int j = 0; j < m; ++j) {
      S* dj = dpoints.col(j).data();
      for (int i = 0; i < e; ++i) dj[i] = S(0);
      for (int r = 0; r < terms; ++r) {
        const S coeff = scratch.outer_right(r, j);
        const S* lr = left + static_cast<Eigen::Index>(r) * e;
        for (int i = 0; i < e; ++i) dj[i] += lr[i] * coeff;
      }
    }
  }
  // key_query_h = Wk_h^T q_h.
  for (int h = 0; h < heads; ++h) {
    const auto dkq = scratch.dkey_query.middleCols(h * batch, batch);
    grad_wk.middleRows(h * d, d).noalias() += cache.q.middleRows(h * d, d) * dkq.transpose();
    scratch.dq.middleRows(h * d, d).noalias() = wk.middleRows(h * d, d) * dkq;
  }
  wq_.backward(params, query_in, scratch.dq, &dquery_in);
}

template class CrossAttention<float>;
template class CrossAttention<double>;

}  // namespace parkbench::rl
