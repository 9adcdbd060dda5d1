#include "embedder/pca.h"

#include <gtest/gtest.h>

#include <random>

namespace clrvis {
namespace {

// a known matrix: U diag(s) V^T + mean, with a decaying spectrum
Eigen::MatrixXd Known(int n, int d, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd a(n, d);
  for (int j = 0; j < d; ++j)
    for (int i = 0; i < n; ++i) a(i, j) = g(rng) * 10.0 / (1.0 + j);
  Eigen::MatrixXd rotation(d, d);
  for (int j = 0; j < d; ++j)
    for (int i = 0; i < d; ++i) rotation(i, j) = g(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(rotation);
  const Eigen::MatrixXd q = qr.householderQ();
  return (a * q.transpose()).rowwise() + Eigen::RowVectorXd::LinSpaced(d, -3, 3);
}

// both paths against Eigen's SVD of the centred matrix: the exact one to rounding, the
// randomised one (400 -> 50 on a slowly decaying spectrum, the hard case) to 1e-4
TEST(PcaTest, MatchesEigensSvd) {
  for (auto [n, d, k] : {std::tuple<int, int, int>{200, 12, 3}, {600, 400, 50}}) {
    const double tol = d > 256 ? 1e-4 : 1e-9;
    const Eigen::MatrixXd x = Known(n, d, 7);
    auto pca = Pca(x, k);
    ASSERT_TRUE(pca.ok()) << pca.status().ToString();
    const Eigen::MatrixXd centred = x.rowwise() - x.colwise().mean();
    Eigen::BDCSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
    for (int c = 0; c < k; ++c) {
      const Eigen::VectorXd want = svd.matrixV().col(c);
      const double alignment = std::abs(want.dot(pca->components.col(c)));
      EXPECT_NEAR(alignment, 1.0, tol) << "component " << c << " of " << d;
      const double var = svd.singularValues()(c) * svd.singularValues()(c) / (n - 1);
      EXPECT_NEAR(pca->variances(c), var, tol * var);
    }
    EXPECT_TRUE((pca->components.transpose() * pca->components)
                    .isApprox(Eigen::MatrixXd::Identity(k, k), 1e-9));
    EXPECT_TRUE(pca->projected.isApprox(centred * pca->components));
    // fixed signs: the largest coordinate of each component is positive
    for (int c = 0; c < k; ++c) {
      Eigen::Index arg;
      pca->components.col(c).cwiseAbs().maxCoeff(&arg);
      EXPECT_GT(pca->components(arg, c), 0);
    }
  }
}

TEST(PcaTest, BadInput) {
  EXPECT_FALSE(Pca(Eigen::MatrixXd::Ones(1, 3), 1).ok());
  EXPECT_FALSE(Pca(Eigen::MatrixXd::Ones(5, 3), 4).ok());
  Eigen::MatrixXd nan = Eigen::MatrixXd::Ones(5, 3);
  nan(2, 2) = std::nan("");
  EXPECT_FALSE(Pca(nan, 2).ok());
}

}  // namespace
}  // namespace clrvis
