// Central-difference checks, in double, of every layer and loss of core/nn, and the optimiser
// against hand-computed torch semantics.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "core/nn/gaussian.h"
#include "core/nn/mlp.h"
#include "core/nn/optim.h"
#include "core/nn/testing.h"

namespace clrvis::nn {
namespace {

using testing::ExpectGradientMatches;

MatX<double> RandomMatrix(int rows, int cols, uint64_t seed, double scale = 1.0) {
  return testing::Gaussian(rows, cols, seed, scale);
}

// L = sum(c .* mlp(x)): a loss that weights every output differently
class MlpGradientTest : public ::testing::TestWithParam<Activation> {};

TEST_P(MlpGradientTest, ParamsAndInputGradientsMatchCentralDifferences) {
  MlpSpec spec{5, {7, 6}, 3, GetParam()};
  ASSERT_TRUE(spec.Validate().ok());
  Mlp<double> mlp(spec);
  std::mt19937_64 rng(3);
  VecX<double> params(spec.NumParams());
  OrthogonalInit(spec, {std::sqrt(2.0), std::sqrt(2.0), 1.0}, &rng, params.data());
  params += 0.1 * RandomMatrix(spec.NumParams(), 1, 4);  // non-zero biases too
  const MatX<double> x = RandomMatrix(5, 4, 5);
  const MatX<double> c = RandomMatrix(3, 4, 6);

  auto loss_of_params = [&](const VecX<double>& p) {
    MlpCache<double> cache;
    mlp.Forward(p.data(), x, &cache);
    return (cache.z.back().array() * c.array()).sum();
  };
  MlpCache<double> cache;
  mlp.Forward(params.data(), x, &cache);
  VecX<double> grad = VecX<double>::Zero(spec.NumParams());
  MatX<double> d_x;
  mlp.Backward(params.data(), c, &cache, grad.data(), &d_x);
  ExpectGradientMatches(loss_of_params, params, grad);

  auto loss_of_input = [&](const VecX<double>& flat) {
    MlpCache<double> local;
    mlp.Forward(params.data(), Eigen::Map<const MatX<double>>(flat.data(), 5, 4), &local);
    return (local.z.back().array() * c.array()).sum();
  };
  const VecX<double> x_flat = Eigen::Map<const VecX<double>>(x.data(), x.size());
  const VecX<double> dx_flat = Eigen::Map<const VecX<double>>(d_x.data(), d_x.size());
  ExpectGradientMatches(loss_of_input, x_flat, dx_flat);
}

INSTANTIATE_TEST_SUITE_P(Activations, MlpGradientTest,
                         ::testing::Values(Activation::kTanh, Activation::kRelu));

// Backward adds to the gradient (minibatch accumulation relies on it)
TEST(MlpTest, BackwardAccumulates) {
  MlpSpec spec{3, {4}, 2, Activation::kTanh};
  Mlp<double> mlp(spec);
  std::mt19937_64 rng(1);
  VecX<double> params(spec.NumParams());
  OrthogonalInit(spec, {1.0}, &rng, params.data());
  const MatX<double> x = RandomMatrix(3, 2, 2), d = RandomMatrix(2, 2, 3);
  MlpCache<double> cache;
  mlp.Forward(params.data(), x, &cache);
  VecX<double> once = VecX<double>::Zero(spec.NumParams());
  mlp.Backward(params.data(), d, &cache, once.data());
  VecX<double> twice = VecX<double>::Zero(spec.NumParams());
  mlp.Backward(params.data(), d, &cache, twice.data());
  mlp.Backward(params.data(), d, &cache, twice.data());
  EXPECT_TRUE(twice.isApprox(2 * once));
  EXPECT_EQ(mlp.Penultimate(cache).rows(), 4);
}

TEST(GaussianTest, LogProbMatchesTheDensityFormula) {
  const MatX<double> mean = RandomMatrix(2, 3, 1), a = RandomMatrix(2, 3, 2);
  VecX<double> log_std(2);
  log_std << -0.3, 0.4;
  VecX<double> logp;
  GaussianLogProb(mean, log_std, a, &logp);
  for (int b = 0; b < 3; ++b) {
    double want = 0;
    for (int j = 0; j < 2; ++j) {
      const double s = std::exp(log_std(j));
      want += std::log(std::exp(-0.5 * std::pow((a(j, b) - mean(j, b)) / s, 2)) /
                       (s * std::sqrt(2 * M_PI)));
    }
    EXPECT_NEAR(logp(b), want, 1e-12);
  }
  EXPECT_NEAR(GaussianEntropy(log_std), 2 * (0.5 + 0.5 * std::log(2 * M_PI)) + 0.1, 1e-12);
}

// L = sum(w .* logp): gradients in mean and log_std by central differences
TEST(GaussianTest, LogProbGradientsMatchCentralDifferences) {
  const MatX<double> mean = RandomMatrix(3, 4, 7), a = RandomMatrix(3, 4, 8);
  const VecX<double> w = RandomMatrix(4, 1, 9);
  VecX<double> log_std(3);
  log_std << 0.2, -0.5, 0.1;
  // parameters: mean (12) then log_std (3)
  VecX<double> x(15);
  x << Eigen::Map<const VecX<double>>(mean.data(), 12), log_std;
  auto loss = [&](const VecX<double>& p) {
    MatX<double> m = Eigen::Map<const MatX<double>>(p.data(), 3, 4);
    VecX<double> ls = p.tail(3), logp;
    GaussianLogProb(m, ls, a, &logp);
    return w.dot(logp);
  };
  MatX<double> d_mean;
  VecX<double> d_log_std = VecX<double>::Zero(3);
  GaussianLogProbBackward(mean, log_std, a, w, &d_mean, &d_log_std);
  VecX<double> grad(15);
  grad << Eigen::Map<const VecX<double>>(d_mean.data(), 12), d_log_std;
  ExpectGradientMatches(loss, x, grad);
}

TEST(GaussianTest, SamplesHaveTheRightMoments) {
  MatX<double> mean = MatX<double>::Constant(1, 20000, 0.5);
  VecX<double> log_std(1);
  log_std << std::log(2.0);
  std::mt19937_64 rng(11);
  MatX<double> a;
  GaussianSample(mean, log_std, &rng, &a);
  const double m = a.mean();
  const double var = (a.array() - m).square().mean();
  EXPECT_NEAR(m, 0.5, 0.05);
  EXPECT_NEAR(var, 4.0, 0.15);
}

// two Adam steps by hand with torch's update rule
TEST(OptimTest, AdamFollowsTorch) {
  Adam<double> adam(1, {0.1, 0.9, 0.999, 1e-8});
  double p = 1.0;
  const double g1 = 0.5, g2 = -0.2;
  adam.Step(&g1, &p);
  // step 1: m = 0.05, v = 0.00025; m_hat = 0.5, v_hat = 0.25 -> p -= 0.1 * 0.5 / (0.5 + 1e-8)
  EXPECT_NEAR(p, 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-12);
  const double p1 = p;
  adam.Step(&g2, &p);
  const double m = 0.9 * 0.05 + 0.1 * g2, v = 0.999 * 0.00025 + 0.001 * g2 * g2;
  const double bc1 = 1 - 0.81, bc2 = 1 - 0.999 * 0.999;
  EXPECT_NEAR(p, p1 - 0.1 / bc1 * m / (std::sqrt(v) / std::sqrt(bc2) + 1e-8), 1e-12);
  EXPECT_EQ(adam.step(), 2);
}

TEST(OptimTest, ClipGradNormIsGlobal) {
  double g[4] = {3, 0, 0, 4};  // norm 5
  EXPECT_NEAR(ClipGradNorm(g, 4, 1.0), 5.0, 1e-12);
  EXPECT_NEAR(std::sqrt(g[0] * g[0] + g[3] * g[3]), 1.0, 1e-6);
  EXPECT_NEAR(g[0] / g[3], 0.75, 1e-12);  // direction kept
  double small[2] = {0.1, 0.1};
  ClipGradNorm(small, 2, 1.0);
  EXPECT_EQ(small[0], 0.1);  // under the limit: untouched
}

TEST(OptimTest, OrthogonalInitGivesOrthonormalRowsOrColumnsTimesGain) {
  MlpSpec spec{6, {4}, 9, Activation::kTanh};
  std::mt19937_64 rng(2);
  VecX<double> params(spec.NumParams());
  OrthogonalInit(spec, {2.0, 0.5}, &rng, params.data());
  // layer 0: 4 x 6, rows orthonormal times gain 2
  Eigen::Map<const MatX<double>> w0(params.data(), 4, 6);
  EXPECT_TRUE((w0 * w0.transpose()).isApprox(4.0 * MatX<double>::Identity(4, 4), 1e-9));
  // layer 1: 9 x 4, columns orthonormal times gain 0.5
  Eigen::Map<const MatX<double>> w1(params.data() + spec.WeightOffset(1), 9, 4);
  EXPECT_TRUE((w1.transpose() * w1).isApprox(0.25 * MatX<double>::Identity(4, 4), 1e-9));
  EXPECT_EQ(params.segment(4 * 6, 4).norm(), 0.0);  // biases zero
  // seeded: the same draw again
  std::mt19937_64 rng2(2);
  VecX<double> again(spec.NumParams());
  OrthogonalInit(spec, {2.0, 0.5}, &rng2, again.data());
  EXPECT_EQ(params, again);
}

TEST(OptimTest, LinearAnnealMatchesCleanRL) {
  EXPECT_DOUBLE_EQ(LinearAnneal(1e-3, 1, 10), 1e-3);
  EXPECT_DOUBLE_EQ(LinearAnneal(1e-3, 10, 10), 1e-4);
}

}  // namespace
}  // namespace clrvis::nn
