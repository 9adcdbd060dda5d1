// t-SNE's repulsion for large maps in O(N): the sums of TsneRepulsion (tsne_kernel.h),
//   sum_q[i] = sum_{j != i} q_ij,   f[i] = sum_j q_ij^2 (y_i - y_j),   q_ij = 1 / (1 + |y_i -
//   y_j|^2),
// split as particle-mesh methods split gravity (Hockney & Eastwood's P3M):
//   far field: smooth kernels G1(s) ~ q and G2(s) ~ q^2 (s = |d|^2) equal to q and q^2 beyond a
//     cut-off radius rc and, inside it, their Taylor polynomials in s at rc^2 (so G2 = -dG1/ds
//     and both are C^2 at rc). Charges are spread to a uniform grid of spacing h by cubic
//     Lagrange weights (4 x 4 nodes a point), convolved with G1, G2 dx and G2 dy by FFT (OpenCV's
//     real DFT; linear, not circular, convolution) and gathered back with the same weights;
//   near field: every pair closer than rc, found in cells of side rc / 2 (a cell meets the
//     next two in its row and five in each of the next two rows), adds the exact kernel less
//     the smooth one (q - G1, (q^2 - G2) d) in float, vectorised in whole masked vectors, four
//     points of a cell against each run of slots.
// The grid has at most kMaxNodes nodes a side: h follows the span of the bulk of the map (on
// a ladder of 2^(1/8) steps, so the kernels' spectra are rebuilt only when the span crosses a
// step) and rc = kCutoffSpacings * h, so the near field stays a few hundred pairs a point at
// any size (more only where clusters have collapsed to a point, early on: their pairs are
// exact). The bulk is the box of the 0.5% and 99.5% quantiles of each coordinate, widened by a
// tenth a side; the few points outside it interact with every point exactly.
// Accuracy against the exact sums (tsne_grid_test.cc): Z within 2e-3 and forces within 5e-3
// (summed over points) on spread maps and on collapsed clusters with outliers; about 1e-3 on
// the maps of a real 10k-point optimisation. Deterministic: the result depends on the
// coordinates alone (fixed cell and point order, no threads). Not thread-safe; one instance
// per optimiser.
#pragma once

#include <memory>

namespace clrvis {

struct TsneGridWorkspace;

class TsneGridRepulsion {
 public:
  static constexpr int kMaxNodes = 64;
  static constexpr double kCutoffSpacings = 4.0;

  TsneGridRepulsion();
  ~TsneGridRepulsion();
  TsneGridRepulsion(const TsneGridRepulsion&) = delete;
  TsneGridRepulsion& operator=(const TsneGridRepulsion&) = delete;

  // the same contract as TsneRepulsion
  void Compute(int n, const float* x, const float* y, float* sum_q, float* fx, float* fy);

 private:
  std::unique_ptr<TsneGridWorkspace> w_;
};

}  // namespace clrvis
