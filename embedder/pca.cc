#include "embedder/pca.h"

#include <random>

namespace clrvis {
namespace {

void FixSigns(Eigen::MatrixXd* components) {
  for (Eigen::Index c = 0; c < components->cols(); ++c) {
    Eigen::Index arg = 0;
    components->col(c).cwiseAbs().maxCoeff(&arg);
    if ((*components)(arg, c) < 0) components->col(c) *= -1.0;
  }
}

Eigen::MatrixXd Orthonormal(const Eigen::MatrixXd& a) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  return qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), a.cols());
}

}  // namespace

StatusOr<PcaResult> Pca(const Eigen::MatrixXd& x, int k) {
  const Eigen::Index n = x.rows(), d = x.cols();
  if (n < 2) return InvalidArgument("PCA needs at least 2 points, got " + std::to_string(n));
  if (k < 1 || k > d) {
    return InvalidArgument("PCA to " + std::to_string(k) + " dimensions of " + std::to_string(d) +
                           "-dimensional data");
  }
  if (!x.allFinite()) return InvalidArgument("PCA input has NaN or infinite values");
  const Eigen::RowVectorXd mean = x.colwise().mean();
  const Eigen::MatrixXd centered = x.rowwise() - mean;
  PcaResult r;
  if (d <= 256 || k * 4 > d) {
    const Eigen::MatrixXd cov = (centered.transpose() * centered) / static_cast<double>(n - 1);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
    // eigenvalues ascending: take the last k, largest first
    r.components = eig.eigenvectors().rightCols(k).rowwise().reverse();
    r.variances = eig.eigenvalues().tail(k).reverse();
  } else {
    const Eigen::Index l = std::min<Eigen::Index>(d, k + 20);
    std::mt19937_64 rng(12345);
    std::normal_distribution<double> normal(0.0, 1.0);
    Eigen::MatrixXd omega(d, l);
    for (Eigen::Index j = 0; j < l; ++j)
      for (Eigen::Index i = 0; i < d; ++i) omega(i, j) = normal(rng);
    Eigen::MatrixXd q = Orthonormal(centered * omega);  // n x l
    for (int it = 0; it < 6; ++it) {
      q = Orthonormal(centered * Orthonormal(centered.transpose() * q));
    }
    const Eigen::MatrixXd b = q.transpose() * centered;  // l x d
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(b, Eigen::ComputeThinV);
    r.components = svd.matrixV().leftCols(k);
    r.variances = svd.singularValues().head(k).array().square() / static_cast<double>(n - 1);
  }
  FixSigns(&r.components);
  r.projected = centered * r.components;
  return r;
}

StatusOr<Eigen::MatrixXd> PcaProject(const Eigen::MatrixXd& x, int k) {
  CLRVIS_ASSIGN_OR_RETURN(PcaResult r, Pca(x, k));
  return std::move(r.projected);
}

}  // namespace clrvis
