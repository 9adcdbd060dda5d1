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

// The near field of TsneGridRepulsion (tsne_grid.h), points sorted by cell, cells row by row,
// cell c holding [cell_start[c], cell_start[c + 1]). reach[c * (1 + 2 R) ...], R =
// TsneNearFieldReach, names what the points of cell c meet: the slots up to reach[0] after
// each point, and for each of the next R rows the slots [reach[2r - 1], reach[2r]). Of those
// pairs, the ones closer than rc = sqrt(sc) add the exact kernel less the far field's smooth
// one to both sides, in place:
//   sum_q += q - G1(s),   f += (q^2 - G2(s)) (y_i - y_j) (and the opposite to j),
// G1, G2 the Taylor polynomials of q and q^2 in s = |d|^2 at sc, to third and second order.
// The arrays hold TsneNearFieldPadding slots past the last point (whole vectors are loaded
// and stored; the slots past a range are masked out and left unchanged).
constexpr int TsneNearFieldReach = 2;
constexpr int TsneNearFieldPadding = 16;
void TsneNearField(int cells, const int* cell_start, const int* reach, const float* x,
                   const float* y, float sc, float* sum_q, float* fx, float* fy);

}  // namespace clrvis
