#include "embedder/tsne_kernel.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <vector>

namespace clrvis {

void TsneRepulsion(int n, const float* __restrict x, const float* __restrict y,
                   float* __restrict sum_q, float* __restrict fx, float* __restrict fy) {
  for (int i = 0; i < n; ++i) sum_q[i] = fx[i] = fy[i] = 0.f;
  for (int i = 0; i < n; ++i) {
    const float xi = x[i], yi = y[i];
    float sq = 0.f, ax = 0.f, ay = 0.f;
    int j = i + 1;
#if defined(__AVX512F__)
    // 16 pairs at a time; q by RCP14 alone (relative error < 2^-14, far below what the
    // optimiser notices), the last partial vector masked
    __m512 vsq = _mm512_setzero_ps(), vax = _mm512_setzero_ps(), vay = _mm512_setzero_ps();
    const __m512 vxi = _mm512_set1_ps(xi), vyi = _mm512_set1_ps(yi), one = _mm512_set1_ps(1.f);
    for (; j < n; j += 16) {
      const __mmask16 m = n - j >= 16 ? __mmask16(0xffff) : __mmask16((1u << (n - j)) - 1);
      const __m512 dx = _mm512_sub_ps(vxi, _mm512_maskz_loadu_ps(m, x + j));
      const __m512 dy = _mm512_sub_ps(vyi, _mm512_maskz_loadu_ps(m, y + j));
      const __m512 q =
          _mm512_maskz_rcp14_ps(m, _mm512_fmadd_ps(dx, dx, _mm512_fmadd_ps(dy, dy, one)));
      const __m512 q2 = _mm512_mul_ps(q, q);
      const __m512 q2dx = _mm512_mul_ps(q2, dx), q2dy = _mm512_mul_ps(q2, dy);
      vsq = _mm512_add_ps(vsq, q);
      vax = _mm512_add_ps(vax, q2dx);
      vay = _mm512_add_ps(vay, q2dy);
      _mm512_mask_storeu_ps(sum_q + j, m, _mm512_add_ps(_mm512_maskz_loadu_ps(m, sum_q + j), q));
      _mm512_mask_storeu_ps(fx + j, m, _mm512_sub_ps(_mm512_maskz_loadu_ps(m, fx + j), q2dx));
      _mm512_mask_storeu_ps(fy + j, m, _mm512_sub_ps(_mm512_maskz_loadu_ps(m, fy + j), q2dy));
    }
    sq = _mm512_reduce_add_ps(vsq);
    ax = _mm512_reduce_add_ps(vax);
    ay = _mm512_reduce_add_ps(vay);
#else
    // pairs (i, j > i): the i side is reduced, the j side updated in place, lane by lane
#pragma omp simd reduction(+ : sq, ax, ay)
    for (j = i + 1; j < n; ++j) {
      const float dx = xi - x[j], dy = yi - y[j];
      const float q = 1.f / (1.f + dx * dx + dy * dy);
      const float q2dx = q * q * dx, q2dy = q * q * dy;
      sq += q;
      ax += q2dx;
      ay += q2dy;
      sum_q[j] += q;
      fx[j] -= q2dx;
      fy[j] -= q2dy;
    }
#endif
    sum_q[i] += sq;
    fx[i] += ax;
    fy[i] += ay;
  }
}

namespace {
// scalar on purpose (see TsneAttraction)
__attribute__((optimize("no-tree-vectorize"))) void PackRow(int begin, int end,
                                                            const int* __restrict col,
                                                            const float* __restrict xy,
                                                            float* __restrict px,
                                                            float* __restrict py) {
  for (int k = begin; k < end; ++k) {
    uint64_t both;
    std::memcpy(&both, xy + 2 * static_cast<size_t>(col[k]), sizeof both);
    const uint32_t lo = static_cast<uint32_t>(both), hi = static_cast<uint32_t>(both >> 32);
    std::memcpy(px + (k - begin), &lo, sizeof lo);
    std::memcpy(py + (k - begin), &hi, sizeof hi);
  }
}
}  // namespace

void TsneAttraction(int n, const int* __restrict row_start, const int* __restrict col,
                    const float* __restrict p, const float* __restrict x, const float* __restrict y,
                    float* __restrict ax, float* __restrict ay) {
  // each row's neighbour coordinates are copied with scalar loads first, from an interleaved
  // copy (one 8-byte load a neighbour), into a buffer that stays in L1: on this machine that
  // beats vector gathers, and the arithmetic then runs on contiguous arrays
  thread_local std::vector<float> xy, nx, ny;
  xy.resize(2 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    xy[2 * i] = x[i];
    xy[2 * i + 1] = y[i];
  }
  for (int i = 0; i < n; ++i) {
    const int begin = row_start[i], len = row_start[i + 1] - begin;
    if (nx.size() < static_cast<size_t>(len)) {
      nx.resize(len);
      ny.resize(len);
    }
    float* __restrict px = nx.data();
    float* __restrict py = ny.data();
    PackRow(begin, begin + len, col, xy.data(), px, py);
    const float* __restrict pi = p + begin;
    const float xi = x[i], yi = y[i];
    float sx = 0.f, sy = 0.f;
#pragma omp simd reduction(+ : sx, sy)
    for (int k = 0; k < len; ++k) {
      const float dx = xi - px[k], dy = yi - py[k];
      const float pq = pi[k] / (1.f + dx * dx + dy * dy);
      sx += pq * dx;
      sy += pq * dy;
    }
    ax[i] = sx;
    ay[i] = sy;
  }
}

namespace {
constexpr int kLanes = TsneNearFieldPadding;
// pairs (i, j in [begin, end)) of the near field, the i side returned, the j side updated
inline void NearPairs(float xi, float yi, int begin, int end, const float* __restrict x,
                      const float* __restrict y, float sc, float u, float* __restrict sum_q,
                      float* __restrict fx, float* __restrict fy, float* sq_i, float* fx_i,
                      float* fy_i) {
  const float u2 = u * u, u3 = u2 * u, u4 = u3 * u;
  float sq = 0.f, ax = 0.f, ay = 0.f;
  // whole vectors: the slots past `end` (the arrays are padded) are masked out
  const int padded_end = begin + ((end - begin + kLanes - 1) / kLanes) * kLanes;
#pragma omp simd reduction(+ : sq, ax, ay) simdlen(kLanes)
  for (int j = begin; j < padded_end; ++j) {
    const float dx = xi - x[j], dy = yi - y[j];
    const float s = dx * dx + dy * dy;
    const float q = 1.f / (1.f + s);
    const float t = s - sc;
    const float g1 = u + t * (-u2 + t * (u3 - u4 * t));
    const float g2 = u2 + t * (-2.f * u3 + 3.f * u4 * t);
    const bool inside = s < sc && j < end;
    const float c1 = inside ? q - g1 : 0.f;
    const float c2 = inside ? q * q - g2 : 0.f;
    const float c2dx = c2 * dx, c2dy = c2 * dy;
    sq += c1;
    ax += c2dx;
    ay += c2dy;
    sum_q[j] += c1;
    fx[j] -= c2dx;
    fy[j] -= c2dy;
  }
  *sq_i += sq;
  *fx_i += ax;
  *fy_i += ay;
}
}  // namespace

void TsnePairsBefore(int first, int n, const float* __restrict x, const float* __restrict y,
                     float* __restrict sum_q, float* __restrict fx, float* __restrict fy) {
  for (int i = first; i < n; ++i) {
    const float xi = x[i], yi = y[i];
    float sq = 0.f, ax = 0.f, ay = 0.f;
#pragma omp simd reduction(+ : sq, ax, ay)
    for (int j = 0; j < i; ++j) {
      const float dx = xi - x[j], dy = yi - y[j];
      const float q = 1.f / (1.f + dx * dx + dy * dy);
      const float q2dx = q * q * dx, q2dy = q * q * dy;
      sq += q;
      ax += q2dx;
      ay += q2dy;
      sum_q[j] += q;
      fx[j] -= q2dx;
      fy[j] -= q2dy;
    }
    sum_q[i] += sq;
    fx[i] += ax;
    fy[i] += ay;
  }
}

namespace {
// four points i of one cell against the same slots [begin, end) of other cells: the slots'
// coordinates loaded once for all four, their updates summed over the four before the store
inline void NearPairsOfFour(const float* xi, const float* yi, int begin, int end,
                            const float* __restrict x, const float* __restrict y, float sc, float u,
                            float* __restrict sum_q, float* __restrict fx, float* __restrict fy,
                            float* acc) {
  const float u2 = u * u, u3 = u2 * u, u4 = u3 * u;
  const float x0 = xi[0], x1 = xi[1], x2 = xi[2], x3 = xi[3];
  const float y0 = yi[0], y1 = yi[1], y2 = yi[2], y3 = yi[3];
  float q0 = 0.f, q1 = 0.f, q2 = 0.f, q3 = 0.f;
  float a0 = 0.f, a1 = 0.f, a2 = 0.f, a3 = 0.f;
  float b0 = 0.f, b1 = 0.f, b2 = 0.f, b3 = 0.f;
  const int padded_end = begin + ((end - begin + kLanes - 1) / kLanes) * kLanes;
#pragma omp simd reduction(+ : q0, q1, q2, q3, a0, a1, a2, a3, b0, b1, b2, b3) simdlen(kLanes)
  for (int j = begin; j < padded_end; ++j) {
    const float xj = x[j], yj = y[j];
    float cq = 0.f, cx = 0.f, cy = 0.f;
#define CLRVIS_NEAR_PAIR(XI, YI, Q, A, B)                 \
  {                                                       \
    const float dx = XI - xj, dy = YI - yj;               \
    const float s = dx * dx + dy * dy;                    \
    const float q = 1.f / (1.f + s);                      \
    const float t = s - sc;                               \
    const float g1 = u + t * (-u2 + t * (u3 - u4 * t));   \
    const float g2 = u2 + t * (-2.f * u3 + 3.f * u4 * t); \
    const bool inside = s < sc && j < end;                \
    const float c1 = inside ? q - g1 : 0.f;               \
    const float c2 = inside ? q * q - g2 : 0.f;           \
    Q += c1;                                              \
    A += c2 * dx;                                         \
    B += c2 * dy;                                         \
    cq += c1;                                             \
    cx += c2 * dx;                                        \
    cy += c2 * dy;                                        \
  }
    CLRVIS_NEAR_PAIR(x0, y0, q0, a0, b0)
    CLRVIS_NEAR_PAIR(x1, y1, q1, a1, b1)
    CLRVIS_NEAR_PAIR(x2, y2, q2, a2, b2)
    CLRVIS_NEAR_PAIR(x3, y3, q3, a3, b3)
#undef CLRVIS_NEAR_PAIR
    sum_q[j] += cq;
    fx[j] -= cx;
    fy[j] -= cy;
  }
  const float sums[12] = {q0, q1, q2, q3, a0, a1, a2, a3, b0, b1, b2, b3};
  for (int k = 0; k < 12; ++k) acc[k] += sums[k];
}
}  // namespace

void TsneNearField(int cells, const int* __restrict cell_start, const int* __restrict reach,
                   const float* __restrict x, const float* __restrict y, float sc,
                   float* __restrict sum_q, float* __restrict fx, float* __restrict fy) {
  const float u = 1.f / (1.f + sc);
  constexpr int kStride = 1 + 2 * TsneNearFieldReach;
  for (int c = 0; c < cells; ++c) {
    const int* r = reach + static_cast<size_t>(c) * kStride;
    const int first = cell_start[c], last = cell_start[c + 1];
    // within the cell, point by point
    for (int i = first; i < last; ++i) {
      float sq = 0.f, ax = 0.f, ay = 0.f;
      NearPairs(x[i], y[i], i + 1, last, x, y, sc, u, sum_q, fx, fy, &sq, &ax, &ay);
      sum_q[i] += sq;
      fx[i] += ax;
      fy[i] += ay;
    }
    // against the other cells (the same slots for every point of the cell): four at a time
    int i = first;
    for (; i + 4 <= last; i += 4) {
      float acc[12] = {0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f};
      NearPairsOfFour(x + i, y + i, last, r[0], x, y, sc, u, sum_q, fx, fy, acc);
      for (int row = 1; row <= TsneNearFieldReach; ++row) {
        NearPairsOfFour(x + i, y + i, r[2 * row - 1], r[2 * row], x, y, sc, u, sum_q, fx, fy, acc);
      }
      for (int k = 0; k < 4; ++k) {
        sum_q[i + k] += acc[k];
        fx[i + k] += acc[4 + k];
        fy[i + k] += acc[8 + k];
      }
    }
    for (; i < last; ++i) {
      float sq = 0.f, ax = 0.f, ay = 0.f;
      NearPairs(x[i], y[i], last, r[0], x, y, sc, u, sum_q, fx, fy, &sq, &ax, &ay);
      for (int row = 1; row <= TsneNearFieldReach; ++row) {
        NearPairs(x[i], y[i], r[2 * row - 1], r[2 * row], x, y, sc, u, sum_q, fx, fy, &sq, &ax,
                  &ay);
      }
      sum_q[i] += sq;
      fx[i] += ax;
      fy[i] += ay;
    }
  }
}

}  // namespace clrvis
