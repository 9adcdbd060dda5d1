// PCA: projection of N points (rows of x) onto their top k principal components.
// Exact (eigen-decomposition of the covariance) when the dimension is small; for wide inputs
// (D > 256 and k small against D) a randomised subspace iteration (Halko et al.: oversampling
// 20, 6 power iterations, re-orthonormalised each time) that matches the exact components to
// 1e-4 (alignment and variance) even on slowly decaying spectra (tested). Signs are fixed: the
// largest-magnitude coordinate of each component is positive. Deterministic (fixed internal seed).
// Pure function.
#pragma once

#include <Eigen/Dense>

#include "core/status.h"

namespace clrvis {

struct PcaResult {
  Eigen::MatrixXd projected;   // N x k
  Eigen::MatrixXd components;  // D x k, orthonormal columns
  Eigen::VectorXd variances;   // k, explained variance of each component (descending)
};

StatusOr<PcaResult> Pca(const Eigen::MatrixXd& x, int k);
// Pca(x, k).projected
StatusOr<Eigen::MatrixXd> PcaProject(const Eigen::MatrixXd& x, int k);

}  // namespace clrvis
