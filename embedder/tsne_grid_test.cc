#include "embedder/tsne_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "embedder/tsne.h"
#include "embedder/tsne_kernel.h"

namespace clrvis {
namespace {

struct Sums {
  std::vector<float> sum_q, fx, fy;
  explicit Sums(int n) : sum_q(n), fx(n), fy(n) {}
};

// `clusters` 2-D Gaussian clusters of std `radius`, centres uniform in a square of side
// `span`; the first `outliers` points thrown `far` out
void Map(int n, int clusters, double span, double radius, int outliers, double far, uint64_t seed,
         std::vector<float>* x, std::vector<float>* y) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-span / 2, span / 2);
  std::normal_distribution<double> normal(0.0, radius);
  std::vector<double> cx(clusters), cy(clusters);
  for (int c = 0; c < clusters; ++c) {
    cx[c] = uniform(rng);
    cy[c] = uniform(rng);
  }
  x->resize(n);
  y->resize(n);
  for (int i = 0; i < n; ++i) {
    (*x)[i] = static_cast<float>(cx[i % clusters] + normal(rng));
    (*y)[i] = static_cast<float>(cy[i % clusters] + normal(rng));
  }
  for (int i = 0; i < outliers; ++i) {
    const double angle = 2.399963 * i;
    (*x)[i] = static_cast<float>(far * std::cos(angle));
    (*y)[i] = static_cast<float>(far * std::sin(angle));
  }
}

// the relative errors of the grid's sums against the exact ones: Z, the largest sum_q, and
// the forces summed over points
struct Errors {
  double z = 0, sum_q = 0, force = 0;
};
Errors Compare(const std::vector<float>& x, const std::vector<float>& y) {
  const int n = static_cast<int>(x.size());
  Sums exact(n), grid(n);
  TsneRepulsion(n, x.data(), y.data(), exact.sum_q.data(), exact.fx.data(), exact.fy.data());
  TsneGridRepulsion repulsion;
  repulsion.Compute(n, x.data(), y.data(), grid.sum_q.data(), grid.fx.data(), grid.fy.data());
  Errors e;
  double z = 0, z_grid = 0, force = 0, force_error = 0;
  for (int i = 0; i < n; ++i) {
    z += exact.sum_q[i];
    z_grid += grid.sum_q[i];
    e.sum_q = std::max(
        e.sum_q, std::abs(static_cast<double>(grid.sum_q[i]) - exact.sum_q[i]) / exact.sum_q[i]);
    force += std::hypot(exact.fx[i], exact.fy[i]);
    force_error += std::hypot(grid.fx[i] - exact.fx[i], grid.fy[i] - exact.fy[i]);
  }
  e.z = std::abs(z_grid - z) / z;
  e.force = force_error / force;
  return e;
}

TEST(TsneGridTest, MatchesTheExactSumsOnASpreadMap) {
  // a finished map: clusters over ~90 units
  std::vector<float> x, y;
  Map(6000, 30, 80.0, 2.0, 0, 0.0, 1, &x, &y);
  const Errors e = Compare(x, y);
  EXPECT_LT(e.z, 2e-3);
  EXPECT_LT(e.sum_q, 1e-2);
  EXPECT_LT(e.force, 5e-3);
}

TEST(TsneGridTest, MatchesTheExactSumsOnCollapsedClustersWithOutliers) {
  // early exaggeration: clusters collapsed near the origin, a few points flung 100 units out
  std::vector<float> x, y;
  Map(6000, 10, 8.0, 0.2, 40, 100.0, 2, &x, &y);
  const Errors e = Compare(x, y);
  EXPECT_LT(e.z, 2e-3);
  EXPECT_LT(e.sum_q, 1e-2);
  EXPECT_LT(e.force, 5e-3);
}

TEST(TsneGridTest, CoincidentPointsAndAPairAreExact) {
  // every point at one place: q = 1 for each pair, no force
  std::vector<float> x(500, 3.f), y(500, -1.f);
  Sums s(500);
  TsneGridRepulsion repulsion;
  repulsion.Compute(500, x.data(), y.data(), s.sum_q.data(), s.fx.data(), s.fy.data());
  for (int i = 0; i < 500; ++i) {
    ASSERT_NEAR(s.sum_q[i], 499.0, 499.0 * 1e-4);
    ASSERT_NEAR(s.fx[i], 0.0, 1e-3);
    ASSERT_NEAR(s.fy[i], 0.0, 1e-3);
  }
  // two points 1 apart: q = 1/2, f = q^2 d
  std::vector<float> px = {0.f, 1.f}, py = {0.f, 0.f};
  Sums two(2);
  repulsion.Compute(2, px.data(), py.data(), two.sum_q.data(), two.fx.data(), two.fy.data());
  EXPECT_NEAR(two.sum_q[0], 0.5, 1e-3);
  EXPECT_NEAR(two.fx[0], -0.25, 1e-3);
  EXPECT_NEAR(two.fx[1], 0.25, 1e-3);
}

TEST(TsneGridTest, TheSameCoordinatesGiveTheSameBits) {
  std::vector<float> x, y, x2, y2;
  Map(5000, 20, 60.0, 1.5, 10, 80.0, 3, &x, &y);
  Map(5000, 5, 10.0, 0.5, 0, 0.0, 4, &x2, &y2);
  TsneGridRepulsion fresh, used;
  Sums a(5000), b(5000), scratch(5000);
  fresh.Compute(5000, x.data(), y.data(), a.sum_q.data(), a.fx.data(), a.fy.data());
  // an instance that computed another map first (its cached spectra, its buffers)
  used.Compute(5000, x2.data(), y2.data(), scratch.sum_q.data(), scratch.fx.data(),
               scratch.fy.data());
  used.Compute(5000, x.data(), y.data(), b.sum_q.data(), b.fx.data(), b.fy.data());
  EXPECT_EQ(a.sum_q, b.sum_q);
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.fy, b.fy);
}

// the whole optimisation with the grid against the exact sum on the same affinities: the
// issue's bar is a KL within 2% of the exact method's
TEST(TsneGridTest, AGridMapIsAsGoodAsAnExactOne) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 6000, dim = 10, clusters = 12;
  Eigen::MatrixXd centres(clusters, dim), x(n, dim);
  for (int c = 0; c < clusters; ++c)
    for (int d = 0; d < dim; ++d) centres(c, d) = 6.0 * normal(rng);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) x(i, d) = centres(i % clusters, d) + normal(rng);
  TsneConfig exact, grid;
  exact.grid_min_points = n + 1;
  grid.grid_min_points = n;
  auto a = RunTsne(x, exact);
  auto b = RunTsne(x, grid);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT(b->kl_divergence, 1.02 * a->kl_divergence)
      << "exact " << a->kl_divergence << ", grid " << b->kl_divergence;
  auto again = RunTsne(x, grid);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->embedding, b->embedding);
  TsneConfig negative;
  negative.grid_min_points = -1;
  const Status bad = negative.Validate("t.yaml", n);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("grid_min_points"), std::string::npos) << bad.message();
}

}  // namespace
}  // namespace clrvis
