// The inner loops of exact t-SNE (O(N^2) repulsion, sparse attraction), in its own file so it can
// be compiled for speed
// (-O3 -ffast-math -mrecip -fopenmp-simd; with AVX-512 the repulsion is written in intrinsics,
// reciprocal by RCP14 alone) without loosening the rest of the embedder. Deterministic for a
// given binary.
#pragma once

namespace clrvis {

// For every i: sum_q[i] = sum_{j != i} q_ij and (fx[i], fy[i]) = sum_j q_ij^2 (y_i - y_j),
// q_ij = 1 / (1 + |y_i - y_j|^2). Each pair is evaluated once (Newton's third law).
void TsneRepulsion(int n, const float* x, const float* y, float* sum_q, float* fx, float* fy);

// For every i: (ax[i], ay[i]) = sum_j p_ij q_ij (y_i - y_j) over the sparse rows of P (CSR).
void TsneAttraction(int n, const int* row_start, const int* col, const float* p, const float* x,
                    const float* y, float* ax, float* ay);

}  // namespace clrvis
