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

template <class S>
void CrossAttention<S>::forward(const Parameters<S>& params,
                                const Eigen::Ref<const Mat<S>>& query_in,
                                const Eigen::Ref<const Mat<S>>& keys_in,
                                const Eigen::Ref<const Mat<S>>& mask, CrossAttentionCache<S>& cache,
                                Mat<S>& out) const {
  const int batch = static_cast<int>(query_in.cols());
  const int n = static_cast<int>(mask.rows());
  const int heads = num_heads_, d = embed_dim_ / num_heads_;
  const S scale = S(1) / std::sqrt(static_cast<S>(d));
  const auto wk = wk_.weight(params);
  const auto wv = wv_.weight(params);
  const auto bv = wv_.bias(params);
  wq_.forward(params, query_in, cache.q);
  cache.key_query.resize(embed_dim_, heads * batch);
  cache.pooled.resize(embed_dim_, heads * batch);
  cache.weight_sums.resize(heads, batch);
  cache.weights.resize(n, batch * heads);
  cache.context.resize(embed_dim_, batch);
  for (int h = 0; h < heads; ++h)
    cache.key_query.middleCols(h * batch, batch).noalias() =
        wk.middleRows(h * d, d).transpose() * cache.q.middleRows(h * d, d);
  for (int b = 0; b < batch; ++b) {
    const auto points = keys_in.middleCols(b * n, n);
    for (int h = 0; h < heads; ++h) {
      auto w = cache.weights.col(b * heads + h);
      // Scores go into the weight column, then are softmaxed in place (masked_softmax reads
      // score i before it writes weight i).
      w.noalias() = points.transpose() * cache.key_query.col(h * batch + b);
      w *= scale;
      masked_softmax(w.data(), mask.col(b).data(), n, w.data());
      cache.pooled.col(h * batch + b).noalias() = points * w;
      cache.weight_sums(h, b) = w.sum();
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
                                 const Eigen::Ref<const Mat<S>>& keys_in,
                                 const CrossAttentionCache<S>& cache,
                                 const Eigen::Ref<const Mat<S>>& dout,
                                 CrossAttentionScratch<S>& scratch, Mat<S>& dquery_in,
                                 Mat<S>& dkeys_in) const {
  const int batch = static_cast<int>(query_in.cols());
  const int n = static_cast<int>(cache.weights.rows());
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
  dkeys_in.resize(e, static_cast<Eigen::Index>(n) * batch);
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
    const auto points = keys_in.middleCols(b * n, n);
    auto dpoints = dkeys_in.middleCols(b * n, n);
    for (int h = 0; h < heads; ++h) {
      const auto w = cache.weights.col(b * heads + h);
      const auto dpooled = scratch.dpooled.col(h * batch + b);
      // pooled = P w.
      scratch.dweights.noalias() = points.transpose() * dpooled;
      // (The weight sum's own gradient is zero: it is constant, 1 or 0.)
      masked_softmax_backward(w.data(), scratch.dweights.data(), n, scratch.dscores.data());
      // scores = scale P^T key_query. Padded points have ds = 0 and w = 0: zero gradient.
      scratch.dkey_query.col(h * batch + b).noalias() = (points * scratch.dscores) * scale;
      // dP gets the rank-1 terms dpooled w^T and (scale kq) ds^T of every head; they are
      // collected and applied as one E x 2H x N product, which writes dP once.
      scratch.outer_left.col(2 * h) = dpooled;
      scratch.outer_left.col(2 * h + 1) = scale * cache.key_query.col(h * batch + b);
      scratch.outer_right.row(2 * h) = w.transpose();
      scratch.outer_right.row(2 * h + 1) = scratch.dscores.transpose();
    }
    const S* left = scratch.outer_left.data();
    const int terms = 2 * heads;
    for (int j = 0; j < n; ++j) {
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
