// PPO's pieces against direct computations: the loss gradient by central differences (in
// double, in both the unclipped and the clipped regime), GAE by hand, running statistics
// against batch formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/nn/running_stats.h"
#include "core/nn/testing.h"
#include "learner/ppo_loss.h"
#include "learner/rollout.h"

namespace clrvis {
namespace {

using nn::MatX;
using nn::VecX;

MatX<double> Random(int rows, int cols, uint64_t seed, double scale = 1.0) {
  return nn::testing::Gaussian(rows, cols, seed, scale);
}

struct LossFixture {
  ActorCritic<double> agent{4, 2, {6, 5}, nn::Activation::kTanh};
  VecX<double> params;
  Minibatch<double> mb;

  // old_logp_shift moves the behaviour policy away from the current one: 0 keeps ratios near
  // 1 (unclipped), large values push many ratios past the clip range
  explicit LossFixture(double old_logp_shift) {
    std::mt19937_64 rng(1);
    params.resize(agent.NumParams());
    agent.Init(-0.2, &rng, params.data());
    params += 0.3 * Random(agent.NumParams(), 1, 2);
    const int b = 9;
    mb.obs = Random(4, b, 3);
    mb.actions = Random(2, b, 4);
    nn::MlpCache<double> cache;
    agent.actor().Forward(params.data(), mb.obs, &cache);
    nn::GaussianLogProb<double>(cache.z.back(), agent.LogStd(params.data()), mb.actions,
                                &mb.old_logp);
    const VecX<double> shift = Random(b, 1, 5, old_logp_shift);
    mb.old_logp += shift;
    mb.advantages = Random(b, 1, 6);
    mb.returns = Random(b, 1, 7);
    mb.old_values = mb.returns + Random(b, 1, 8, 0.5);
  }
};

void CheckGradient(double shift, const PpoCoefficients& coefs) {
  LossFixture f(shift);
  PpoLoss<double> loss(&f.agent);
  VecX<double> grad = VecX<double>::Zero(f.agent.NumParams());
  const LossStats stats = loss.Compute(f.params.data(), f.mb, coefs, grad.data());
  EXPECT_TRUE(std::isfinite(stats.loss));
  PpoLoss<double> other(&f.agent);
  nn::testing::ExpectGradientMatches(
      [&](const VecX<double>& p) {
        VecX<double> scratch = VecX<double>::Zero(p.size());
        return other.Compute(p.data(), f.mb, coefs, scratch.data()).loss;
      },
      f.params, grad);
}

TEST(PpoLossTest, GradientMatchesCentralDifferencesUnclipped) {
  CheckGradient(0.0, {0.2, false, true, 0.01, 0.5});
}

TEST(PpoLossTest, GradientMatchesCentralDifferencesWithClipping) {
  // ratios far from 1 and a clipped value loss: exercises every branch of the backward pass
  CheckGradient(1.5, {0.2, true, true, 0.05, 0.9});
  CheckGradient(1.5, {0.3, false, false, 0.0, 0.95});
}

TEST(PpoLossTest, DiagnosticsAtTheBehaviourPolicy) {
  LossFixture f(0.0);
  PpoLoss<double> loss(&f.agent);
  VecX<double> grad = VecX<double>::Zero(f.agent.NumParams());
  const LossStats s =
      loss.Compute(f.params.data(), f.mb, {0.2, false, true, 0.0, 0.5}, grad.data());
  EXPECT_NEAR(s.approx_kl, 0.0, 1e-12);  // ratio == 1 everywhere
  EXPECT_EQ(s.clip_fraction, 0.0);
  EXPECT_NEAR(s.pg_loss, 0.0, 1e-9);  // normalised advantages have mean 0
  EXPECT_NEAR(s.entropy, 2 * (0.5 + nn::kHalfLog2Pi) + f.agent.LogStd(f.params.data()).sum(),
              1e-12);
}

// A hand-made rollout of 2 envs x 3 steps: a truncation in env 0, a termination in env 1
TEST(GaeTest, MatchesHandComputation) {
  RolloutBuffer b;
  b.Resize(3, 2, 1, 1);
  const double g = 0.9, l = 0.8;
  // index t * 2 + e
  const float r[6] = {1, 2, 3, 4, 5, 6}, v[6] = {0.5, 0.1, 0.2, 0.3, 0.4, 0.6};
  const float nv[6] = {0.2, 0.3, 9.0 /*V(final obs)*/, 0 /*unused*/, 0.7, 0.8};
  for (int i = 0; i < 6; ++i) {
    b.rewards(i) = r[i];
    b.values(i) = v[i];
    b.next_values(i) = nv[i];
  }
  b.truncated[2] = 1;   // env 0, t 1
  b.terminated[3] = 1;  // env 1, t 1
  ComputeGae(g, l, &b);
  // env 0: t2 is the rollout's end (bootstrap 0.7); t1 truncated (bootstrap 9, no carry)
  const double d02 = 5 + g * 0.7 - 0.4, d01 = 3 + g * 9.0 - 0.2, d00 = 1 + g * 0.2 - 0.5;
  EXPECT_NEAR(b.advantages(4), d02, 1e-5);
  EXPECT_NEAR(b.advantages(2), d01, 1e-5);
  EXPECT_NEAR(b.advantages(0), d00 + g * l * d01, 1e-5);
  // env 1: t1 terminated (no bootstrap, no carry)
  const double d12 = 6 + g * 0.8 - 0.6, d11 = 4 - 0.3, d10 = 2 + g * 0.3 - 0.1;
  EXPECT_NEAR(b.advantages(5), d12, 1e-5);
  EXPECT_NEAR(b.advantages(3), d11, 1e-5);
  EXPECT_NEAR(b.advantages(1), d10 + g * l * d11, 1e-5);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(b.returns(i), b.advantages(i) + v[i], 1e-5);
}

TEST(GaeTest, ExplainedVarianceOfAPerfectAndAUselessCritic) {
  VecX<float> ret(4);
  ret << 1, 2, 3, 4;
  EXPECT_NEAR(ExplainedVariance(ret, ret), 1.0, 1e-9);
  VecX<float> flat = VecX<float>::Constant(4, 2.5f);
  EXPECT_NEAR(ExplainedVariance(flat, ret), 0.0, 1e-6);
}

TEST(RunningStatsTest, MatchesBatchMeanAndVariance) {
  RunningMeanStd rms(2);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(3.0, 2.0);
  std::vector<Eigen::Vector2d> xs;
  for (int i = 0; i < 5000; ++i) {
    Eigen::Vector2d x(n(rng), -n(rng));
    xs.push_back(x);
    rms.Update(x.data());
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero(), var = Eigen::Vector2d::Zero();
  for (const auto& x : xs) mean += x / xs.size();
  for (const auto& x : xs) var += (x - mean).cwiseProduct(x - mean) / xs.size();
  EXPECT_NEAR(rms.mean(0), mean(0), 1e-6);
  EXPECT_NEAR(rms.mean(1), mean(1), 1e-6);
  EXPECT_NEAR(rms.var(0), var(0), 1e-3);
  EXPECT_NEAR(rms.count, 5000 + 1e-4, 1e-9);
}

TEST(RunningStatsTest, ObsNormalizerClipsAndRewardScalerResetsAtDone) {
  ObsNormalizer norm(1, 10.0);
  for (double x : {0.0, 1.0, 0.0, 1.0}) norm.Update(&x);
  const double far = 1e6;
  float z = 0;
  norm.Normalize(&far, &z);
  EXPECT_EQ(z, 10.0f);

  RewardScaler scaler(2, 0.5);
  scaler.Scale(0, 1.0, false);
  EXPECT_DOUBLE_EQ(scaler.returns()[0], 1.0);
  scaler.Scale(0, 1.0, true);  // return 1.5 counted, then reset
  EXPECT_DOUBLE_EQ(scaler.returns()[0], 0.0);
  EXPECT_DOUBLE_EQ(scaler.returns()[1], 0.0);  // other env untouched
}

}  // namespace
}  // namespace clrvis
