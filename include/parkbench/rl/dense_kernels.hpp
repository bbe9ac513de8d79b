#pragma once
// The float32 matrix kernels of the network's layers (Linear, the attention projections), on
// column-major blocks with one sample per column.
//
// Every output element is one sequential sum in a fixed order (its init, then the terms in
// increasing index of the summed dimension), whatever the batch width, the column's position or
// the thread. So a sample's forward is the same bits in a batch of 1 or of 4096, and skipping a
// term that is exactly zero (a padded point's zero gradient) leaves the result unchanged.
//
// Two instruction sets, picked once at load time: AVX2 + FMA (eight floats a register, fused
// multiply-add) where the CPU has both, else a portable one (separate multiply and add, what the
// compiler's baseline vectorises). The two differ in the last bits (fused rounding), so a run
// repeats bit for bit on machines that pick the same set; PARKBENCH_KERNELS=generic in the
// environment forces the portable set.
#include <cstddef>

#include "parkbench/core/field_table.hpp"

namespace parkbench::rl::kernels {

enum class Isa { Generic, Avx2Fma };
inline constexpr config::Choice<Isa> kIsaNames[] = {{"generic", Isa::Generic},
                                                    {"avx2_fma", Isa::Avx2Fma}};
//! Its name in kIsaNames.
const char* to_string(Isa isa);
//! The set in use.
Isa active_isa();
//! Whether this CPU (and build) can run `isa`.
bool supported(Isa isa);
//! Switches the set for the whole process (tests and benchmarks compare them). Not thread-safe:
//! call it while no kernel runs. Throws parkbench::Error if `isa` is not supported here.
void set_isa(Isa isa);

// All matrices are column-major; ld* is the distance between the starts of two columns
// (>= the rows). Dense W (out x in) and outputs (ld = rows).

//! y(:, j) = f(W x(:, j) + b) for j < n. W is out x in, x is in x n, y is out x n; `bias` (out
//! values) may be null (no bias); f is ReLU if `relu`, else identity. y must not alias W, b or x.
void affine(const float* weight, const float* bias, int out, int in, const float* x, int ldx, int n,
            float* y, bool relu);

//! dW += dy x^T, i.e. dW(i, k) += sum_j dy(i, j) x(k, j) for j in increasing order. dy is
//! out x n, x is in x n, dW is out x in.
void accumulate_outer(const float* dy, int lddy, int out, const float* x, int ldx, int in, int n,
                      float* dw);

//! db(i) += sum_j dy(i, j), j in increasing order. dy is out x n.
void accumulate_row_sums(const float* dy, int lddy, int out, int n, float* db);

//! g(i) *= [y(i) > 0] for i < n: ReLU's backward from its output y (no rounding: both sets give
//! the same bits, those of Eigen's `g *= (y > 0).cast<float>()`).
void relu_backward(const float* y, float* g, std::ptrdiff_t n);

//! dx = W^T dy. W is out x in, dy is out x n, dx is in x n (must not alias the others).
//! Uses a thread-local copy of W^T (grows once per thread).
void transposed_product(const float* weight, int out, int in, const float* dy, int lddy, int n,
                        float* dx);

}  // namespace parkbench::rl::kernels
