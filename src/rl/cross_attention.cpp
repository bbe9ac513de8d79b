#include "parkbench/rl/cross_attention.hpp"

#include <cassert>
#include <cmath>

#include "parkbench/rl/masked_softmax.hpp"

namespace parkbench::rl {

template <class S>
CrossAttention<S>::CrossAttention(Parameters<S>& params, int embed_dim, int num_heads,
                                  const std::string& name)
    : embed_dim_(embed_dim), num_heads_(num_heads),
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
                                const Eigen::Ref<const Mat<S>>& mask,
                                CrossAttentionCache<S>& cache, Mat<S>& out) const {
  const int batch = static_cast<int>(query_in.cols());
  const int n = static_cast<int>(mask.rows());
  const int d = embed_dim_ / num_heads_;
  const S scale = S(1) / std::sqrt(static_cast<S>(d));
  wq_.forward(params, query_in, cache.q);
  wk_.forward(params, keys_in, cache.k);
  wv_.forward(params, keys_in, cache.v);
  cache.weights.resize(n, batch * num_heads_);
  cache.context.resize(embed_dim_, batch);
  for (int b = 0; b < batch; ++b) {
    for (int h = 0; h < num_heads_; ++h) {
      const auto k_bh = cache.k.block(h * d, b * n, d, n);
      const auto v_bh = cache.v.block(h * d, b * n, d, n);
      auto w = cache.weights.col(b * num_heads_ + h);
      // Scores go into the weight column first, then are softmaxed in place (aliasing-safe:
      // masked_softmax reads score i before writing weight i, and the max pass is separate).
      w.noalias() = (k_bh.transpose() * cache.q.block(h * d, b, d, 1)) * scale;
      masked_softmax(w.data(), mask.col(b).data(), n, w.data());
      cache.context.block(h * d, b, d, 1).noalias() = v_bh * w;
    }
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
  const int d = embed_dim_ / num_heads_;
  const S scale = S(1) / std::sqrt(static_cast<S>(d));
  wo_.backward(params, cache.context, dout, &scratch.dcontext);
  scratch.dq.resize(embed_dim_, batch);
  scratch.dk.resize(embed_dim_, static_cast<Eigen::Index>(n) * batch);
  scratch.dv.resize(embed_dim_, static_cast<Eigen::Index>(n) * batch);
  scratch.dweights.resize(n);
  scratch.dscores.resize(n);
  for (int b = 0; b < batch; ++b) {
    for (int h = 0; h < num_heads_; ++h) {
      const auto w = cache.weights.col(b * num_heads_ + h);
      const auto k_bh = cache.k.block(h * d, b * n, d, n);
      const auto v_bh = cache.v.block(h * d, b * n, d, n);
      const auto dc = scratch.dcontext.block(h * d, b, d, 1);
      // context = V w  ->  dV = dc w^T, dw = V^T dc.
      scratch.dv.block(h * d, b * n, d, n).noalias() = dc * w.transpose();
      scratch.dweights.noalias() = v_bh.transpose() * dc;
      masked_softmax_backward(w.data(), scratch.dweights.data(), n, scratch.dscores.data());
      // scores = scale K^T q  ->  dq = scale K ds, dK = scale q ds^T.
      scratch.dq.block(h * d, b, d, 1).noalias() = (k_bh * scratch.dscores) * scale;
      scratch.dk.block(h * d, b * n, d, n).noalias() =
          (cache.q.block(h * d, b, d, 1) * scratch.dscores.transpose()) * scale;
    }
  }
  wq_.backward(params, query_in, scratch.dq, &dquery_in);
  wk_.backward(params, keys_in, scratch.dk, &dkeys_in);
  // dkeys_in = Wk^T dK + Wv^T dV (keys and values come from the same embeddings).
  params.gradient(wv_.weight_offset(), embed_dim_, embed_dim_).noalias() +=
      scratch.dv * keys_in.transpose();
  params.gradient(wv_.bias_offset(), embed_dim_, 1).col(0) += scratch.dv.rowwise().sum();
  dkeys_in.noalias() += wv_.weight(params).transpose() * scratch.dv;
}

template class CrossAttention<float>;
template class CrossAttention<double>;

}  // namespace parkbench::rl
