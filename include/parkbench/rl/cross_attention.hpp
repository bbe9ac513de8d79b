#pragma once
// Masked multi-head cross-attention (paper section 3.2, Fig. "feature extractor"): the ego
// embedding is the single query; the obstacle-point embeddings are keys and values.
//   q = Wq e + bq, k_n = Wk p_n + bk, v_n = Wv p_n + bv        (per sample)
//   a_hn = masked_softmax_n(q_h . k_hn / sqrt(d)),  d = embed_dim / num_heads
//   c_h = sum_n a_hn v_hn,  out = Wo [c_1; ...; c_H] + bo
// A sample with no valid point gets a = 0, c = 0 and out = bo.
#include <string>
#include <vector>

#include "parkbench/rl/linear.hpp"

namespace parkbench::rl {

//! Where each sample's valid points sit in a compacted key matrix (valid points only, so that
//! the point encoder and the attention cost O(valid points)): sample b owns columns
//! [offsets[b], offsets[b + 1]), and column p is point slots[p] (0 .. max_points - 1) of its
//! observation.
struct PointSegments {
  int max_points{0};
  std::vector<int> offsets;  //!< B + 1 entries
  std::vector<int> slots;    //!< one per compacted column
  int samples() const { return offsets.empty() ? 0 : static_cast<int>(offsets.size()) - 1; }
  int total() const { return offsets.empty() ? 0 : offsets.back(); }
  //! From an N x B mask (> 0.5 valid). Allocates only on growth.
  template <class Derived>
  void assign(const Eigen::MatrixBase<Derived>& mask) {
    max_points = static_cast<int>(mask.rows());
    const auto batch = static_cast<int>(mask.cols());
    offsets.resize(static_cast<std::size_t>(batch) + 1);
    slots.clear();
    offsets[0] = 0;
    for (int b = 0; b < batch; ++b) {
      for (int n = 0; n < max_points; ++n)
        if (mask(n, b) > 0.5) slots.push_back(n);
      offsets[static_cast<std::size_t>(b) + 1] = static_cast<int>(slots.size());
    }
  }
};

//! What backward needs from forward. Shapes for batch B, N points, embed E, H heads, d = E/H.
//! The keys and values are never materialised: with one query per sample,
//!   q_h . (Wk_h p_n + bk_h) = (Wk_h^T q_h) . p_n + const   (the constant cancels in the softmax)
//!   sum_n a_n (Wv_h p_n + bv_h) = Wv_h (P a) + (sum_n a_n) bv_h
//! which costs O(E N) per sample and head instead of O(E^2 N). (So bk gets zero gradient, as it
//! has in the textbook form: a constant shift of the scores does not change the softmax.)
template <class S>
struct CrossAttentionCache {
  Mat<S> q;                //!< E x B
  Mat<S> key_query;        //!< E x (H*B), column h*B + b: Wk_h^T q_h
  Mat<S> pooled;           //!< E x (H*B), column h*B + b: P_b a_hb (attention-pooled embeddings)
  Mat<S> weight_sums;      //!< H x B: sum of the weights, 1 (or 0 with no valid point)
  Mat<S> weights;          //!< N x (B*H), column b*H + h: attention of head h of sample b
  Mat<S> context;          //!< E x B, heads stacked (input of Wo)
  PointSegments segments;  //!< the masked forward's compaction (its backward reuses it)
  Mat<S> compact_keys;     //!< the masked forward's valid keys
};

//! Scratch for backward, kept by the caller so repeated calls do not allocate.
template <class S>
struct CrossAttentionScratch {
  Mat<S> dcontext, dq, dpooled, dkey_query, dkeys;
  Mat<S> outer_left, outer_right;  //!< E x 2H and 2H x N: one sample's rank-1 terms of dP
  Vec<S> dweights, dscores, compact_weights;
};

template <class S>
class CrossAttention {
public:
  CrossAttention() = default;
  //! Registers "<name>.{q,k,v,out}.{weight,bias}". embed_dim % num_heads must be 0 (checked
  //! by NetworkConfig::validate; here only asserted).
  CrossAttention(Parameters<S>& params, int embed_dim, int num_heads, const std::string& name);

  int embed_dim() const { return embed_dim_; }
  int num_heads() const { return num_heads_; }
  const Linear<S>& query() const { return wq_; }
  const Linear<S>& key() const { return wk_; }
  const Linear<S>& value() const { return wv_; }
  const Linear<S>& output() const { return wo_; }

  //! Orthogonal init with `gain` for all four projections, zero biases.
  void init(Parameters<S>& params, Rng& rng, double gain) const;

  //! query_in: E x B; keys_in: E x (N*B); mask: N x B (1 valid, 0 padding); out: E x B.
  void forward(const Parameters<S>& params, const Eigen::Ref<const Mat<S>>& query_in,
               const Eigen::Ref<const Mat<S>>& keys_in, const Eigen::Ref<const Mat<S>>& mask,
               CrossAttentionCache<S>& cache, Mat<S>& out) const;
  //! Accumulates all projection gradients; writes dquery_in (E x B) and dkeys_in (E x N*B).
  //! Masked points get exactly zero gradient from the attention.
  void backward(Parameters<S>& params, const Eigen::Ref<const Mat<S>>& query_in,
                const Eigen::Ref<const Mat<S>>& keys_in, const CrossAttentionCache<S>& cache,
                const Eigen::Ref<const Mat<S>>& dout, CrossAttentionScratch<S>& scratch,
                Mat<S>& dquery_in, Mat<S>& dkeys_in) const;

  //! The same on compacted keys: keys is E x segments.total(), every column a valid point.
  //! cache.weights keeps the N x (B*H) layout of the masked form (zero for absent points).
  void forward(const Parameters<S>& params, const Eigen::Ref<const Mat<S>>& query_in,
               const Eigen::Ref<const Mat<S>>& keys, const PointSegments& segments,
               CrossAttentionCache<S>& cache, Mat<S>& out) const;
  //! dkeys is E x segments.total(). `segments` must be those of the forward.
  void backward(Parameters<S>& params, const Eigen::Ref<const Mat<S>>& query_in,
                const Eigen::Ref<const Mat<S>>& keys, const PointSegments& segments,
                const CrossAttentionCache<S>& cache, const Eigen::Ref<const Mat<S>>& dout,
                CrossAttentionScratch<S>& scratch, Mat<S>& dquery_in, Mat<S>& dkeys) const;

private:
  int embed_dim_{0};
  int num_heads_{1};
  Linear<S> wq_, wk_, wv_, wo_;
};

extern template class CrossAttention<float>;
extern template class CrossAttention<double>;

}  // namespace parkbench::rl
