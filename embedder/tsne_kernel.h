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

// The sums of TsneRepulsion for the pairs (i, j < i), i in [first, n), added in place.
void TsnePairsBefore(int first, int n, const float* x, const float* y, float* sum_q, float* fx,
                     float* fy);

// The near field of TsneGridRepulsion (tsne_grid.h), points sorted by cell: for every i, the
// pairs (i, j) with j in (i, a_end[i]) and in [b_begin[i], b_end[i]) closer than rc = sqrt(sc)
// add the exact kernel less the far field's smooth one to both sides, in place:
//   sum_q += q - G1(s),   f += (q^2 - G2(s)) (y_i - y_j) (and the opposite to j),
// G1, G2 the Taylor polynomials of q and q^2 in s = |d|^2 at sc, to third and second order.
void TsneNearField(int n, const float* x, const float* y, const int* a_end, const int* b_begin,
                   const int* b_end, float sc, float* sum_q, float* fx, float* fy);

}  // namespace clrvis
