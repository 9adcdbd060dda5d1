// t-SNE (van der Maaten & Hinton 2008) of N points to 2-D, with the exact objective:
//   P: Gaussian affinities of each point's 3*perplexity nearest neighbours, each row's
//      bandwidth found by bisection so its entropy is log(perplexity), symmetrised
//      p_ij = (p_j|i + p_i|j) / 2N (as sklearn and bhtsne);
//   Q: Student-t, q_ij = (1 + |y_i - y_j|^2)^-1 / Z over all pairs.
// The gradient 4 sum_j (p_ij - q_ij) q_ij Z (y_i - y_j): attraction over the sparse P,
// repulsion over all N^2 pairs in a vectorised float loop (at N = 2000 this beats Barnes-Hut
// and FFT interpolation, whose per-point overheads only pay off at larger N; see
// bench/RESULTS.md) or, from grid_min_points up, by a grid far field and an exact near field
// (tsne_grid.h). Optimiser as sklearn: early exaggeration with momentum 0.5, then
// momentum 0.8, delta-bar-delta gains (min 0.01). PCA initialisation scaled to std 1e-4.
// A config with iterations 1000 and learning_rate N / 48 reproduces sklearn 1.2's defaults.
// Deterministic: the same input and seed give the same output bit for bit. Not thread-safe.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/status.h"
#include "embedder/tsne_grid.h"

namespace clrvis {

class YamlFields;

struct TsneConfig {
  double perplexity = 30.0;  // paper
  // 250 exaggerated + 500 normal iterations with a learning rate of N / 12 (Belkina et al.
  // 2019, openTSNE's defaults): at N = 2000 this ends with a lower exact KL than sklearn's
  // 1000 iterations at its "auto" rate N / 48, in three quarters of the time (bench/RESULTS.md)
  int iterations = 750;                              // total
  int exaggeration_iterations = 250;                 // sklearn, bhtsne, openTSNE
  double early_exaggeration = 12.0;                  // sklearn, bhtsne, openTSNE
  double learning_rate = 0.0;                        // 0 = "auto": max(N / early_exaggeration, 50)
  double momentum_early = 0.5, momentum_late = 0.8;  // sklearn
  double min_gain = 0.01;                            // sklearn
  bool pca_init = true;                              // PCA initialisation (sklearn >= 1.2 default)
  // maps of this many points or more sum the repulsion on a grid (tsne_grid.h), O(N) instead
  // of O(N^2); smaller ones exactly. Above the map's size = always exact.
  int grid_min_points = 5000;
  uint64_t seed = 0;  // random initialisation when pca_init is false
  Status Validate(const std::string& where, int num_points) const;
};
void ReadFields(YamlFields* fields, TsneConfig* out);

// Sparse row-normalised-then-symmetrised affinities.
struct SparseAffinities {
  int n = 0;
  std::vector<int> row_start;  // n + 1
  std::vector<int> col;
  std::vector<double> val;  // sums to 1 over all entries
  // entropy of each conditional row p_.|i (natural log) after calibration, and its target
  std::vector<double> row_entropy;
  double target_entropy = 0;
};

// Exact k-nearest neighbours (squared Euclidean) and per-row bisection for the perplexity.
StatusOr<SparseAffinities> ComputeAffinities(const Eigen::MatrixXd& x, double perplexity);

struct TsneResult {
  Eigen::MatrixXd embedding;  // N x 2
  double kl_divergence = 0;   // exact KL(P || Q) of the final embedding
  double seconds = 0;
};

// x is N x D (points are rows). progress(iteration, kl or NaN) is called every 50 iterations.
StatusOr<TsneResult> RunTsne(const Eigen::MatrixXd& x, const TsneConfig& config,
                             const std::function<void(int)>& progress = {});

// The gradient of KL(P || Q) (P scaled by `exaggeration`) at the embedding (px, py), as the
// optimiser uses it: dx[i] = dC/dy_i,x. pval is p.val in float.
// With `grid` the repulsion is the grid's, else exact.
struct TsneWorkspace {
  std::vector<float> sum_q, fx, fy, ax, ay;
  std::unique_ptr<TsneGridRepulsion> grid;
};
void TsneGradient(const SparseAffinities& p, const float* pval, const float* px, const float* py,
                  float exaggeration, TsneWorkspace* workspace, float* dx, float* dy);

// Exact KL(P || Q) of `embedding` (N x 2) under affinities `p`.
double KlDivergence(const SparseAffinities& p, const Eigen::MatrixXd& embedding);

}  // namespace clrvis
