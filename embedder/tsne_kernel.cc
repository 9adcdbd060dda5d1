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
// pairs (i, j in [begin, end)) of the near field, the i side returned, the j side updated
inline void NearPairs(float xi, float yi, int begin, int end, const float* __restrict x,
                      const float* __restrict y, float sc, float u, float* __restrict sum_q,
                      float* __restrict fx, float* __restrict fy, float* sq_i, float* fx_i,
                      float* fy_i) {
  const float u2 = u * u, u3 = u2 * u, u4 = u3 * u;
  float sq = 0.f, ax = 0.f, ay = 0.f;
#pragma omp simd reduction(+ : sq, ax, ay)
  for (int j = begin; j < end; ++j) {
    const float dx = xi - x[j], dy = yi - y[j];
    const float s = dx * dx + dy * dy;
    const float q = 1.f / (1.f + s);
    const float t = s - sc;
    const float g1 = u + t * (-u2 + t * (u3 - u4 * t));
    const float g2 = u2 + t * (-2.f * u3 + 3.f * u4 * t);
    const bool inside = s < sc;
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

void TsneNearField(int n, const float* __restrict x, const float* __restrict y,
                   const int* __restrict a_end, const int* __restrict b_begin,
                   const int* __restrict b_end, float sc, float* __restrict sum_q,
                   float* __restrict fx, float* __restrict fy) {
  const float u = 1.f / (1.f + sc);
  for (int i = 0; i < n; ++i) {
    float sq = 0.f, ax = 0.f, ay = 0.f;
    NearPairs(x[i], y[i], i + 1, a_end[i], x, y, sc, u, sum_q, fx, fy, &sq, &ax, &ay);
    NearPairs(x[i], y[i], b_begin[i], b_end[i], x, y, sc, u, sum_q, fx, fy, &sq, &ax, &ay);
    sum_q[i] += sq;
    fx[i] += ax;
    fy[i] += ay;
  }
}

}  // namespace clrvis
