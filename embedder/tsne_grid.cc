#include "embedder/tsne_grid.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "embedder/tsne_kernel.h"

namespace clrvis {

struct TsneGridWorkspace {
  // far field
  std::vector<int> node_x, node_y;  // each point's first stencil node
  std::vector<float> wx, wy;        // its 4 weights a dimension
  cv::Mat charge, charge_spectrum, product, potential[3];
  cv::Mat kernel_spectrum[3];  // G1, G2 dx, G2 dy; for spectrum_key below
  int spectrum_step = 0, spectrum_rows = 0, spectrum_cols = 0;
  // near field, points sorted by cell
  std::vector<int> cell_of, cell_start, fill, order, reach;
  std::vector<float> xs, ys, sq, fx, fy;
  // the bulk and the outliers
  std::vector<int> bulk, outliers, all;
  std::vector<float> scratch, ax, ay, asq, afx, afy;
};

TsneGridRepulsion::TsneGridRepulsion() : w_(std::make_unique<TsneGridWorkspace>()) {}
TsneGridRepulsion::~TsneGridRepulsion() = default;

namespace {

constexpr int kCellReach = TsneNearFieldReach;

// cubic Lagrange weights of the nodes at -1, 0, 1, 2 at t in [0, 1)
inline void CubicWeights(double t, float* w) {
  w[0] = static_cast<float>(-t * (t - 1) * (t - 2) / 6);
  w[1] = static_cast<float>((t + 1) * (t - 1) * (t - 2) / 2);
  w[2] = static_cast<float>(-(t + 1) * t * (t - 2) / 2);
  w[3] = static_cast<float>((t + 1) * t * (t - 1) / 6);
}

// the far-field kernels at squared distance s, cut-off sc: q and q^2 outside, their Taylor
// polynomials in s at sc inside
inline double FarQ(double s, double sc) {
  if (s >= sc) return 1.0 / (1.0 + s);
  const double u = 1.0 / (1.0 + sc), t = s - sc;
  return u + t * (-u * u + t * (u * u * u - u * u * u * u * t));
}
inline double FarQ2(double s, double sc) {
  if (s >= sc) return 1.0 / ((1.0 + s) * (1.0 + s));
  const double u = 1.0 / (1.0 + sc), t = s - sc;
  return u * u + t * (-2.0 * u * u * u + 3.0 * u * u * u * u * t);
}

// the three kernels sampled at every node offset of a rows x cols transform, wrapped around
// (offsets up to half the size each way; the grid's charges never reach further), transformed
void KernelSpectra(int rows, int cols, double h, double sc, cv::Mat* spectra) {
  cv::Mat k[3];
  for (cv::Mat& m : k) m.create(rows, cols, CV_32F);
  for (int r = 0; r < rows; ++r) {
    const int dr = r <= rows / 2 ? r : r - rows;
    float* k0 = k[0].ptr<float>(r);
    float* k1 = k[1].ptr<float>(r);
    float* k2 = k[2].ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      const int dc = c <= cols / 2 ? c : c - cols;
      const double ox = dc * h, oy = dr * h, s = ox * ox + oy * oy;
      const double g2 = FarQ2(s, sc);
      k0[c] = static_cast<float>(FarQ(s, sc));
      k1[c] = static_cast<float>(g2 * ox);
      k2[c] = static_cast<float>(g2 * oy);
    }
  }
  for (int m = 0; m < 3; ++m) cv::dft(k[m], spectra[m], 0);
}

// the grid and the near field over n points, all inside the box [x_lo, x_hi] x [y_lo, y_hi]
void GridAndNearField(TsneGridWorkspace& w, int n, const float* x, const float* y, float x_lo,
                      float x_hi, float y_lo, float y_hi, float* sum_q, float* fx, float* fy) {
  const double span_x = static_cast<double>(x_hi) - x_lo, span_y = static_cast<double>(y_hi) - y_lo;
  const double span = std::max({span_x, span_y, 1e-20});
  // spacing: the smallest step of the 2^(1/8) ladder that fits the span in kMaxNodes - 4
  // intervals (each point's stencil reaches one node below and two above its own)
  const int step =
      static_cast<int>(std::ceil(8.0 * std::log2(span / (TsneGridRepulsion::kMaxNodes - 4))));
  const double h = std::exp2(step / 8.0);
  const double rc = TsneGridRepulsion::kCutoffSpacings * h, sc = rc * rc;
  const int nodes_x = static_cast<int>(span_x / h) + 4, nodes_y = static_cast<int>(span_y / h) + 4;
  const int cols = cv::getOptimalDFTSize(2 * nodes_x - 1);
  const int rows = cv::getOptimalDFTSize(2 * nodes_y - 1);
  if (step != w.spectrum_step || rows != w.spectrum_rows || cols != w.spectrum_cols ||
      w.kernel_spectrum[0].empty()) {
    KernelSpectra(rows, cols, h, sc, w.kernel_spectrum);
    w.spectrum_step = step;
    w.spectrum_rows = rows;
    w.spectrum_cols = cols;
  }

  // far field: spread unit charges, convolve, gather
  const double x0 = x_lo - h, y0 = y_lo - h;  // node 0
  w.node_x.resize(n);
  w.node_y.resize(n);
  w.wx.resize(4 * static_cast<size_t>(n));
  w.wy.resize(4 * static_cast<size_t>(n));
  w.charge.create(rows, cols, CV_32F);  // reused while the size stays
  w.charge.setTo(0);
  for (int i = 0; i < n; ++i) {
    const double u = (x[i] - x0) / h, v = (y[i] - y0) / h;
    const int bx = std::clamp(static_cast<int>(u), 1, nodes_x - 3);
    const int by = std::clamp(static_cast<int>(v), 1, nodes_y - 3);
    w.node_x[i] = bx - 1;
    w.node_y[i] = by - 1;
    float* wxi = &w.wx[4 * static_cast<size_t>(i)];
    float* wyi = &w.wy[4 * static_cast<size_t>(i)];
    CubicWeights(u - bx, wxi);
    CubicWeights(v - by, wyi);
    for (int a = 0; a < 4; ++a) {
      float* row = w.charge.ptr<float>(by - 1 + a) + (bx - 1);
      for (int b = 0; b < 4; ++b) row[b] += wyi[a] * wxi[b];
    }
  }
  cv::dft(w.charge, w.charge_spectrum, 0, nodes_y);
  for (int m = 0; m < 3; ++m) {
    cv::mulSpectrums(w.charge_spectrum, w.kernel_spectrum[m], w.product, 0);
    cv::dft(w.product, w.potential[m], cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT,
            nodes_y);
  }
  const float self = static_cast<float>(FarQ(0.0, sc));  // each point's own term, not a pair
  for (int i = 0; i < n; ++i) {
    const float* wxi = &w.wx[4 * static_cast<size_t>(i)];
    const float* wyi = &w.wy[4 * static_cast<size_t>(i)];
    float phi[3] = {0.f, 0.f, 0.f};
    for (int m = 0; m < 3; ++m) {
      for (int a = 0; a < 4; ++a) {
        const float* row = w.potential[m].ptr<float>(w.node_y[i] + a) + w.node_x[i];
        float along = 0.f;
        for (int b = 0; b < 4; ++b) along += wxi[b] * row[b];
        phi[m] += wyi[a] * along;
      }
    }
    sum_q[i] = phi[0] - self;
    fx[i] = phi[1];
    fy[i] = phi[2];
  }

  // near field: points sorted by cell of side >= rc / kCellReach (row by row, index order
  // inside a cell)
  const double cell_min = rc / kCellReach;
  const int cells_x = std::max(1, static_cast<int>(span_x / cell_min));
  const int cells_y = std::max(1, static_cast<int>(span_y / cell_min));
  const double cell_w = std::max(span_x / cells_x, 1e-30);
  const double cell_h = std::max(span_y / cells_y, 1e-30);
  const int cells = cells_x * cells_y;
  w.cell_of.resize(n);
  w.cell_start.assign(cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    const int cx = std::min(cells_x - 1, static_cast<int>((x[i] - x_lo) / cell_w));
    const int cy = std::min(cells_y - 1, static_cast<int>((y[i] - y_lo) / cell_h));
    w.cell_of[i] = cy * cells_x + cx;
    ++w.cell_start[w.cell_of[i] + 1];
  }
  for (int c = 0; c < cells; ++c) w.cell_start[c + 1] += w.cell_start[c];
  w.order.resize(n);
  w.xs.assign(n + TsneNearFieldPadding, 0.f);
  w.ys.assign(n + TsneNearFieldPadding, 0.f);
  {
    std::vector<int>& fill = w.fill;
    fill.assign(w.cell_start.begin(), w.cell_start.end() - 1);
    for (int i = 0; i < n; ++i) {
      const int slot = fill[w.cell_of[i]]++;
      w.order[slot] = i;
      w.xs[slot] = x[i];
      w.ys[slot] = y[i];
    }
  }
  // what each cell's points meet: the rest of their cell and the next kCellReach in the row,
  // and in each of the next kCellReach rows the cells within kCellReach columns
  constexpr int kStride = 1 + 2 * kCellReach;
  w.reach.assign(static_cast<size_t>(cells) * kStride, 0);
  for (int cy = 0; cy < cells_y; ++cy) {
    for (int cx = 0; cx < cells_x; ++cx) {
      const int c = cy * cells_x + cx;
      int* r = &w.reach[static_cast<size_t>(c) * kStride];
      r[0] = w.cell_start[cy * cells_x + std::min(cx + kCellReach, cells_x - 1) + 1];
      for (int row = 1; row <= kCellReach && cy + row < cells_y; ++row) {
        const int base = (cy + row) * cells_x;
        r[2 * row - 1] = w.cell_start[base + std::max(cx - kCellReach, 0)];
        r[2 * row] = w.cell_start[base + std::min(cx + kCellReach, cells_x - 1) + 1];
      }
    }
  }
  w.sq.assign(n + TsneNearFieldPadding, 0.f);
  w.fx.assign(n + TsneNearFieldPadding, 0.f);
  w.fy.assign(n + TsneNearFieldPadding, 0.f);
  TsneNearField(cells, w.cell_start.data(), w.reach.data(), w.xs.data(), w.ys.data(),
                static_cast<float>(sc), w.sq.data(), w.fx.data(), w.fy.data());
  for (int s = 0; s < n; ++s) {
    const int i = w.order[s];
    sum_q[i] += w.sq[s];
    fx[i] += w.fx[s];
    fy[i] += w.fy[s];
  }
}

}  // namespace

void TsneGridRepulsion::Compute(int n, const float* x, const float* y, float* sum_q, float* fx,
                                float* fy) {
  TsneGridWorkspace& w = *w_;
  // the bulk: inside the box of the 0.5% and 99.5% quantiles of each coordinate, widened by a
  // tenth a side. Early in the optimisation a few points fly far out while the clusters sit
  // collapsed near the origin; a grid spanning them all would put every cluster in one cell.
  // The few outside interact with every point exactly.
  w.scratch.assign(x, x + n);
  const int lo_rank = n / 200, hi_rank = n - 1 - n / 200;
  auto quantiles = [&](float* lo, float* hi) {
    std::nth_element(w.scratch.begin(), w.scratch.begin() + lo_rank, w.scratch.end());
    *lo = w.scratch[lo_rank];
    std::nth_element(w.scratch.begin() + lo_rank, w.scratch.begin() + hi_rank, w.scratch.end());
    *hi = w.scratch[hi_rank];
    const float margin = 0.1f * (*hi - *lo);
    *lo -= margin;
    *hi += margin;
  };
  float x_lo, x_hi, y_lo, y_hi;
  quantiles(&x_lo, &x_hi);
  w.scratch.assign(y, y + n);
  quantiles(&y_lo, &y_hi);
  // bulk first, then the outliers, each in index order
  w.bulk.clear();
  w.outliers.clear();
  for (int i = 0; i < n; ++i) {
    const bool inside = x[i] >= x_lo && x[i] <= x_hi && y[i] >= y_lo && y[i] <= y_hi;
    (inside ? w.bulk : w.outliers).push_back(i);
  }
  const int nb = static_cast<int>(w.bulk.size());
  w.all.assign(w.bulk.begin(), w.bulk.end());
  w.all.insert(w.all.end(), w.outliers.begin(), w.outliers.end());
  w.ax.resize(n);
  w.ay.resize(n);
  for (int s = 0; s < n; ++s) {
    w.ax[s] = x[w.all[s]];
    w.ay[s] = y[w.all[s]];
  }
  w.asq.assign(n, 0.f);
  w.afx.assign(n, 0.f);
  w.afy.assign(n, 0.f);
  if (nb > 0) {
    GridAndNearField(w, nb, w.ax.data(), w.ay.data(), x_lo, x_hi, y_lo, y_hi, w.asq.data(),
                     w.afx.data(), w.afy.data());
  }
  TsnePairsBefore(nb, n, w.ax.data(), w.ay.data(), w.asq.data(), w.afx.data(), w.afy.data());
  for (int s = 0; s < n; ++s) {
    sum_q[w.all[s]] = w.asq[s];
    fx[w.all[s]] = w.afx[s];
    fy[w.all[s]] = w.afy[s];
  }
}

}  // namespace clrvis
