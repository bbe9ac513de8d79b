// Both instruction sets of rl/dense_kernels.hpp share one description of the work, a Block:
//   out(i, c) = init(i, c) + sum_{t < depth} a[t * lda + i] * b[t * sbt + c * sbc]
// for rows i and columns c, the sum taken in increasing t. The AVX2 one computes register tiles
// of 16 rows x up to 4 columns (eight accumulators, each weight vector loaded once per four
// columns); the portable one a column at a time.
#include "parkbench/rl/dense_kernels.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "parkbench/core/error.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define PARKBENCH_HAVE_AVX2_KERNELS 1
#define PARKBENCH_AVX2 __attribute__((target("avx2,fma")))
#else
#define PARKBENCH_HAVE_AVX2_KERNELS 0
#endif

namespace parkbench::rl::kernels {

namespace {

enum class Init { Zero, Bias, Accumulate };

struct Block {
  const float* a{nullptr};
  int lda{0};
  int depth{0};
  const float* b{nullptr};
  int sbt{0}, sbc{0};
  float* out{nullptr};
  int ldo{0};
  int rows{0}, cols{0};
  Init init{Init::Zero};
  const float* bias{nullptr};  //!< Init::Bias: rows values
  bool relu{false};
};

void run_generic(const Block& k) {
  for (int c = 0; c < k.cols; ++c) {
    float* o = k.out + static_cast<std::ptrdiff_t>(c) * k.ldo;
    if (k.init == Init::Zero)
      for (int i = 0; i < k.rows; ++i) o[i] = 0.0f;
    else if (k.init == Init::Bias)
      for (int i = 0; i < k.rows; ++i) o[i] = k.bias[i];
    const float* bc = k.b + static_cast<std::ptrdiff_t>(c) * k.sbc;
    for (int t = 0; t < k.depth; ++t) {
      const float bt = bc[static_cast<std::ptrdiff_t>(t) * k.sbt];
      const float* at = k.a + static_cast<std::ptrdiff_t>(t) * k.lda;
      for (int i = 0; i < k.rows; ++i) o[i] += at[i] * bt;
    }
    if (k.relu)
      for (int i = 0; i < k.rows; ++i) o[i] = o[i] > 0.0f ? o[i] : 0.0f;
  }
}

#if PARKBENCH_HAVE_AVX2_KERNELS

PARKBENCH_AVX2 inline __m256i lane_mask(int lanes) {
  const __m256i index = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(lanes), index);
}

PARKBENCH_AVX2 inline __m256 load8(const float* p, bool full, __m256i mask) {
  return full ? _mm256_loadu_ps(p) : _mm256_maskload_ps(p, mask);
}

PARKBENCH_AVX2 inline void store8(float* p, __m256 v, bool full, __m256i mask) {
  if (full)
    _mm256_storeu_ps(p, v);
  else
    _mm256_maskstore_ps(p, mask, v);
}

//! Rows [i0, i0 + 16) (masked beyond k.rows) of columns [c0, c0 + C).
template <int C, bool Full>
PARKBENCH_AVX2 void tile_avx2(const Block& k, int i0, int c0, __m256i m0, __m256i m1) {
  __m256 acc0[C], acc1[C];
  float* out = k.out + i0 + static_cast<std::ptrdiff_t>(c0) * k.ldo;
  for (int c = 0; c < C; ++c) {
    if (k.init == Init::Zero) {
      acc0[c] = acc1[c] = _mm256_setzero_ps();
    } else {
      const float* from = k.init == Init::Bias ? k.bias + i0 : out + c * k.ldo;
      acc0[c] = load8(from, Full, m0);
      acc1[c] = load8(from + 8, Full, m1);
    }
  }
  const float* a = k.a + i0;
  const float* b = k.b + static_cast<std::ptrdiff_t>(c0) * k.sbc;
  for (int t = 0; t < k.depth; ++t, a += k.lda, b += k.sbt) {
    const __m256 w0 = load8(a, Full, m0);
    const __m256 w1 = load8(a + 8, Full, m1);
    for (int c = 0; c < C; ++c) {
      const __m256 x = _mm256_broadcast_ss(b + c * k.sbc);
      acc0[c] = _mm256_fmadd_ps(w0, x, acc0[c]);
      acc1[c] = _mm256_fmadd_ps(w1, x, acc1[c]);
    }
  }
  const __m256 zero = _mm256_setzero_ps();
  for (int c = 0; c < C; ++c) {
    if (k.relu) {
      acc0[c] = _mm256_max_ps(acc0[c], zero);
      acc1[c] = _mm256_max_ps(acc1[c], zero);
    }
    store8(out + c * k.ldo, acc0[c], Full, m0);
    store8(out + c * k.ldo + 8, acc1[c], Full, m1);
  }
}

template <bool Full>
PARKBENCH_AVX2 void row_block_avx2(const Block& k, int i0, __m256i m0, __m256i m1) {
  int c = 0;
  for (; c + 4 <= k.cols; c += 4) tile_avx2<4, Full>(k, i0, c, m0, m1);
  switch (k.cols - c) {
    case 3:
      tile_avx2<3, Full>(k, i0, c, m0, m1);
      break;
    case 2:
      tile_avx2<2, Full>(k, i0, c, m0, m1);
      break;
    case 1:
      tile_avx2<1, Full>(k, i0, c, m0, m1);
      break;
    default:
      break;
  }
}

PARKBENCH_AVX2 void run_avx2(const Block& k) {
  for (int i0 = 0; i0 < k.rows; i0 += 16) {
    const int rows = std::min(16, k.rows - i0);
    if (rows == 16)
      row_block_avx2<true>(k, i0, _mm256_setzero_si256(), _mm256_setzero_si256());
    else
      row_block_avx2<false>(k, i0, lane_mask(std::min(rows, 8)), lane_mask(rows - 8));
  }
}

PARKBENCH_AVX2 void relu_backward_avx2(const float* y, float* g, std::ptrdiff_t n) {
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
  std::ptrdiff_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 keep = _mm256_and_ps(_mm256_cmp_ps(_mm256_loadu_ps(y + i), zero, _CMP_GT_OQ), one);
    _mm256_storeu_ps(g + i, _mm256_mul_ps(_mm256_loadu_ps(g + i), keep));
  }
  for (; i < n; ++i) g[i] *= y[i] > 0.0f ? 1.0f : 0.0f;
}

//! The row sums with eight rows a register; adds in the same order as the portable loop.
PARKBENCH_AVX2 void row_sums_avx2(const float* dy, int lddy, int out, int n, float* db) {
  int i = 0;
  for (; i + 8 <= out; i += 8) {
    __m256 acc = _mm256_loadu_ps(db + i);
    for (int j = 0; j < n; ++j)
      acc = _mm256_add_ps(acc, _mm256_loadu_ps(dy + i + static_cast<std::ptrdiff_t>(j) * lddy));
    _mm256_storeu_ps(db + i, acc);
  }
  for (; i < out; ++i) {
    float acc = db[i];
    for (int j = 0; j < n; ++j) acc += dy[i + static_cast<std::ptrdiff_t>(j) * lddy];
    db[i] = acc;
  }
}

#endif

bool cpu_has_avx2_fma() {
#if PARKBENCH_HAVE_AVX2_KERNELS
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

Isa initial_isa() {
  const char* forced = std::getenv("PARKBENCH_KERNELS");
  if (forced && std::strcmp(forced, to_string(Isa::Generic)) == 0) return Isa::Generic;
  return cpu_has_avx2_fma() ? Isa::Avx2Fma : Isa::Generic;
}

Isa& current() {
  static Isa isa = initial_isa();
  return isa;
}

void run(const Block& k) {
  if (k.rows <= 0 || k.cols <= 0) return;
#if PARKBENCH_HAVE_AVX2_KERNELS
  if (current() == Isa::Avx2Fma) {
    run_avx2(k);
    return;
  }
#endif
  run_generic(k);
}

}  // namespace

const char* to_string(Isa isa) { return config::name_of(isa, kIsaNames); }

Isa active_isa() { return current(); }

bool supported(Isa isa) { return isa == Isa::Generic || cpu_has_avx2_fma(); }

void set_isa(Isa isa) {
  if (!supported(isa))
    throw Error(std::string("kernels::set_isa: this CPU or build cannot run ") + to_string(isa));
  current() = isa;
}

void affine(const float* weight, const float* bias, int out, int in, const float* x, int ldx, int n,
            float* y, bool relu) {
  Block k;
  k.a = weight;
  k.lda = out;
  k.depth = in;
  k.b = x;
  k.sbt = 1;
  k.sbc = ldx;
  k.out = y;
  k.ldo = out;
  k.rows = out;
  k.cols = n;
  k.init = bias ? Init::Bias : Init::Zero;
  k.bias = bias;
  k.relu = relu;
  run(k);
}

void accumulate_outer(const float* dy, int lddy, int out, const float* x, int ldx, int in, int n,
                      float* dw) {
  Block k;
  k.a = dy;
  k.lda = lddy;
  k.depth = n;
  k.b = x;
  k.sbt = ldx;
  k.sbc = 1;
  k.out = dw;
  k.ldo = out;
  k.rows = out;
  k.cols = in;
  k.init = Init::Accumulate;
  run(k);
}

void accumulate_row_sums(const float* dy, int lddy, int out, int n, float* db) {
  // No multiply: both sets give the same bits (each row's sum in increasing j).
#if PARKBENCH_HAVE_AVX2_KERNELS
  if (current() == Isa::Avx2Fma) {
    row_sums_avx2(dy, lddy, out, n, db);
    return;
  }
#endif
  for (int j = 0; j < n; ++j) {
    const float* col = dy + static_cast<std::ptrdiff_t>(j) * lddy;
    for (int i = 0; i < out; ++i) db[i] += col[i];
  }
}

void relu_backward(const float* y, float* g, std::ptrdiff_t n) {
#if PARKBENCH_HAVE_AVX2_KERNELS
  if (current() == Isa::Avx2Fma) {
    relu_backward_avx2(y, g, n);
    return;
  }
#endif
  for (std::ptrdiff_t i = 0; i < n; ++i) g[i] *= y[i] > 0.0f ? 1.0f : 0.0f;
}

void transposed_product(const float* weight, int out, int in, const float* dy, int lddy, int n,
                        float* dx) {
  thread_local std::vector<float> transposed;
  transposed.resize(static_cast<std::size_t>(out) * static_cast<std::size_t>(in));
  // In 16 x 16 blocks: a plain double loop strides one side by a whole column per element,
  // and for the 128 x 128 trunk layers that missed L1 on every store.
  constexpr int kTile = 16;
  float* to = transposed.data();
  for (int r0 = 0; r0 < in; r0 += kTile)
    for (int c0 = 0; c0 < out; c0 += kTile) {
      const int r1 = std::min(in, r0 + kTile), c1 = std::min(out, c0 + kTile);
      for (int r = r0; r < r1; ++r) {
        const float* from = weight + static_cast<std::ptrdiff_t>(r) * out;
        for (int c = c0; c < c1; ++c) to[r + static_cast<std::ptrdiff_t>(c) * in] = from[c];
      }
    }
  Block k;
  k.a = transposed.data();
  k.lda = in;
  k.depth = out;
  k.b = dy;
  k.sbt = 1;
  k.sbc = lddy;
  k.out = dx;
  k.ldo = in;
  k.rows = in;
  k.cols = n;
  k.init = Init::Zero;
  run(k);
}

}  // namespace parkbench::rl::kernels
