#include "embedder/tsne.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "embedder/npy.h"

namespace clrvis {
namespace {

// `clusters` Gaussian blobs of `per` points in `dim` dimensions, centres `spread` apart
Eigen::MatrixXd Blobs(int clusters, int per, int dim, double spread, uint64_t seed,
                      std::vector<int>* labels) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd centres(clusters, dim);
  for (int c = 0; c < clusters; ++c)
    for (int d = 0; d < dim; ++d) centres(c, d) = spread * n(rng);
  Eigen::MatrixXd x(clusters * per, dim);
  for (int c = 0; c < clusters; ++c) {
    for (int k = 0; k < per; ++k) {
      for (int d = 0; d < dim; ++d) x(c * per + k, d) = centres(c, d) + n(rng);
      if (labels) labels->push_back(c);
    }
  }
  return x;
}

TEST(TsneTest, PerplexityCalibrationHitsTheTargetEntropyForEveryPoint) {
  for (double perplexity : {5.0, 30.0}) {
    const Eigen::MatrixXd x = Blobs(3, 100, 8, 4.0, 1, nullptr);
    auto p = ComputeAffinities(x, perplexity);
    ASSERT_TRUE(p.ok());
    ASSERT_EQ(p->row_entropy.size(), 300u);
    for (double h : p->row_entropy) EXPECT_NEAR(h, std::log(perplexity), 1e-4);
    double total = 0;
    for (double v : p->val) total += v;
    EXPECT_NEAR(total, 1.0, 1e-9);
    // symmetric: p_ij == p_ji
    for (int i = 0; i < p->n; ++i) {
      for (int k = p->row_start[i]; k < p->row_start[i + 1]; ++k) {
        const int j = p->col[k];
        double back = -1;
        for (int m = p->row_start[j]; m < p->row_start[j + 1]; ++m) {
          if (p->col[m] == i) back = p->val[m];
        }
        ASSERT_NEAR(back, p->val[k], 1e-15);
      }
    }
  }
}

// the optimiser's gradient (float, vectorised) against central differences of the exact KL
TEST(TsneTest, GradientMatchesCentralDifferencesOfTheKl) {
  const Eigen::MatrixXd x = Blobs(2, 10, 4, 3.0, 2, nullptr);
  auto p = ComputeAffinities(x, 5.0);
  ASSERT_TRUE(p.ok());
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd y(20, 2);
  for (int i = 0; i < 20; ++i) y.row(i) << n(rng), n(rng);
  std::vector<float> px(20), py(20), dx(20), dy(20), pval(p->val.begin(), p->val.end());
  for (int i = 0; i < 20; ++i) {
    px[i] = static_cast<float>(y(i, 0));
    py[i] = static_cast<float>(y(i, 1));
  }
  TsneWorkspace w;
  TsneGradient(*p, pval.data(), px.data(), py.data(), 1.f, &w, dx.data(), dy.data());
  const double h = 1e-6;
  for (int i = 0; i < 20; ++i) {
    for (int c = 0; c < 2; ++c) {
      Eigen::MatrixXd plus = y, minus = y;
      plus(i, c) += h;
      minus(i, c) -= h;
      const double numeric = (KlDivergence(*p, plus) - KlDivergence(*p, minus)) / (2 * h);
      const double analytic = c == 0 ? dx[i] : dy[i];
      EXPECT_NEAR(analytic, numeric, 1e-4 + 1e-3 * std::abs(numeric)) << i << "," << c;
    }
  }
}

// well-separated clusters stay apart: each point's 10 map neighbours share its cluster
TEST(TsneTest, SeparatesWellSeparatedClusters) {
  std::vector<int> labels;
  const Eigen::MatrixXd x = Blobs(4, 75, 10, 10.0, 4, &labels);
  TsneConfig config;
  auto r = RunTsne(x, config);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const Eigen::MatrixXd& y = r->embedding;
  int agree = 0, total = 0;
  for (int i = 0; i < 300; ++i) {
    std::vector<std::pair<double, int>> d;
    for (int j = 0; j < 300; ++j) {
      if (j != i) d.push_back({(y.row(i) - y.row(j)).squaredNorm(), j});
    }
    std::partial_sort(d.begin(), d.begin() + 10, d.end());
    for (int k = 0; k < 10; ++k) agree += labels[d[k].second] == labels[i], ++total;
  }
  EXPECT_GE(static_cast<double>(agree) / total, 0.99);
  EXPECT_TRUE(std::isfinite(r->kl_divergence));
  EXPECT_GT(r->kl_divergence, 0.0);
}

TEST(TsneTest, DeterministicUnderASeed) {
  const Eigen::MatrixXd x = Blobs(3, 40, 6, 5.0, 5, nullptr);
  TsneConfig config;
  config.iterations = 300;
  for (bool pca : {true, false}) {
    config.pca_init = pca;
    config.seed = 9;
    auto a = RunTsne(x, config), b = RunTsne(x, config);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(a->embedding == b->embedding);
  }
}

TEST(TsneTest, BadInputIsAClearError) {
  Eigen::MatrixXd x = Blobs(2, 10, 3, 3.0, 6, nullptr);
  TsneConfig config;  // perplexity 30 > 20 points
  auto too_large = RunTsne(x, config);
  ASSERT_FALSE(too_large.ok());
  EXPECT_NE(too_large.status().message().find("perplexity"), std::string::npos);
  EXPECT_NE(too_large.status().message().find("less than the number of points (20)"),
            std::string::npos)
      << too_large.status().message();
  config.perplexity = 5;
  x(3, 1) = std::nan("");
  auto nan = RunTsne(x, config);
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.status().message().find("NaN"), std::string::npos);
  EXPECT_FALSE(RunTsne(Eigen::MatrixXd(1, 3), config).ok());
}

TEST(NpyTest, RoundTripsAndRejectsBadFiles) {
  const std::string dir = ::testing::TempDir();
  Eigen::MatrixXd m(3, 2);
  m << 1, 2, 3, 4, 5, 6.5;
  for (bool f64 : {false, true}) {
    ASSERT_TRUE(WriteNpy(dir + "/m.npy", m, f64).ok());
    auto back = ReadNpy(dir + "/m.npy");
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_TRUE(*back == m);
  }
  ASSERT_TRUE(WriteCsv(dir + "/m.csv", m).ok());
  EXPECT_TRUE(*ReadMatrix(dir + "/m.csv") == m);
  // a 3-D array is refused with its shape
  {
    std::ofstream out(dir + "/cube.npy", std::ios::binary);
    std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2, 2), }";
    while ((10 + header.size() + 1) % 64) header += ' ';
    header += '\n';
    out.write("\x93NUMPY\x01\x00", 8);
    const uint16_t len = static_cast<uint16_t>(header.size());
    out.write(reinterpret_cast<const char*>(&len), 2);
    out << header << std::string(32, '\0');
  }
  auto cube = ReadNpy(dir + "/cube.npy");
  ASSERT_FALSE(cube.ok());
  EXPECT_NE(cube.status().message().find("2-D"), std::string::npos);
  std::ofstream(dir + "/junk.npy") << "hello";
  EXPECT_NE(ReadNpy(dir + "/junk.npy").status().message().find("not a .npy"), std::string::npos);
  std::ofstream(dir + "/ragged.csv") << "1,2\n3\n";
  EXPECT_NE(ReadCsv(dir + "/ragged.csv").status().message().find(":2:"), std::string::npos);
  EXPECT_EQ(ReadMatrix(dir + "/none.npy").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace clrvis
