// The Bradley-Terry reward model: loss and gradient against an independent double-precision
// computation; a linear model agrees with logistic regression on state differences; the
// ordering of a known reward is recovered from cluster rankings and from DRLHP pairs.
#include "learner/reward_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "core/nn/testing.h"
#include "labeler/drlhp.h"
#include "learner/reward_learning.h"

namespace clrvis {
namespace {

using nn::MatX;
using nn::VecX;

Eigen::MatrixXd Gaussian(int rows, int cols, uint64_t seed, double scale = 1.0) {
  return nn::testing::Gaussian(rows, cols, seed, scale);
}

// BT cross-entropy computed directly, in double, from the model's parameters
double DirectLoss(const RewardModel& model, const VecX<double>& params, const PairBatch& batch,
                  double random_response = 0) {
  nn::Mlp<double> mlp(model.spec());
  auto standardise = [&](const MatX<float>& raw) {
    MatX<double> x = raw.cast<double>();
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      x.col(j) = (x.col(j) - model.input_mean()).cwiseQuotient(model.input_std());
    }
    return x;
  };
  nn::MlpCache<double> c0, c1;
  mlp.Forward(params.data(), standardise(batch.first), &c0);
  mlp.Forward(params.data(), standardise(batch.second), &c1);
  double loss = 0;
  for (Eigen::Index b = 0; b < batch.first.cols(); ++b) {
    const double p =
        random_response / 2 + (1 - random_response) * std::exp(c0.z.back()(0, b)) /
                                  (std::exp(c0.z.back()(0, b)) + std::exp(c1.z.back()(0, b)));
    const double y = batch.preference(b);
    loss -= (y * std::log(p) + (1 - y) * std::log(1 - p)) / batch.first.cols();
  }
  return loss;
}

TEST(RewardModelTest, LossAndGradientMatchADirectComputation) {
  for (const double random_response : {0.0, 0.1}) {
    SCOPED_TRACE(random_response);
    RewardModelConfig config;
    config.hidden = {5, 4};
    config.random_response = random_response;
    RewardModel model(3, config, 1);
    model.SetInputStatistics(Gaussian(3, 50, 2, 2.0));
    // non-zero biases: with zero ones a sample whose first layer is all off puts the next
    // layer exactly on the ReLU kink, where central differences are not the derivative
    model.params() += (0.3 * Gaussian(static_cast<int>(model.params().size()), 1, 9)).cast<float>();
    PairBatch batch;
    batch.first = Gaussian(3, 6, 3, 2.0).cast<float>();
    batch.second = Gaussian(3, 6, 4, 2.0).cast<float>();
    batch.preference.resize(6);
    batch.preference << 1, 0, 0.5, 1, 1, 0;
    VecX<float> grad = VecX<float>::Zero(model.params().size());
    const double loss = model.LossAndGradient(model.params().data(), batch, grad.data());
    const VecX<double> p = model.params().cast<double>();
    EXPECT_NEAR(loss, DirectLoss(model, p, batch, random_response), 1e-5);
    const double h = 1e-5;
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      VecX<double> plus = p, minus = p;
      plus(i) += h;
      minus(i) -= h;
      const double numeric = (DirectLoss(model, plus, batch, random_response) -
                              DirectLoss(model, minus, batch, random_response)) /
                             (2 * h);
      EXPECT_NEAR(grad(i), numeric, 1e-4 + 1e-3 * std::abs(numeric)) << "param " << i;
    }
  }
}

// With no hidden layer r(s) = w . (s - mu) / sigma + b, so P(s0 > s1) = sigmoid(w . x) with
// x = (s0 - s1) / sigma: the fit is logistic regression without intercept on x.
TEST(RewardModelTest, LinearModelAgreesWithLogisticRegression) {
  const int d = 4, n = 2000;
  const Eigen::MatrixXd s0 = Gaussian(d, n, 5, 1.5), s1 = Gaussian(d, n, 6, 1.5);
  Eigen::Vector4d w_true(0.8, -0.5, 0.3, 0.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  PairBatch batch;
  batch.first = s0.cast<float>();
  batch.second = s1.cast<float>();
  batch.preference.resize(n);
  for (int b = 0; b < n; ++b) {
    const double logit = w_true.dot(s0.col(b) - s1.col(b));
    batch.preference(b) = u(rng) < 1 / (1 + std::exp(-logit)) ? 1.f : 0.f;
  }
  RewardModelConfig config;
  config.hidden = {};
  config.learning_rate = 0.05;
  RewardModel model(d, config, 8);
  Eigen::MatrixXd all(d, 2 * n);
  all << s0, s1;
  model.SetInputStatistics(all);
  for (int k = 0; k < 4000; ++k) {
    model.adam().set_lr(0.05 * std::pow(0.998, k));
    model.TrainStep(batch);
  }
  // Newton's method on the same data, in double
  Eigen::MatrixXd x(d, n);
  for (int b = 0; b < n; ++b) x.col(b) = (s0.col(b) - s1.col(b)).cwiseQuotient(model.input_std());
  Eigen::VectorXd w = Eigen::VectorXd::Zero(d);
  for (int it = 0; it < 50; ++it) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(d);
    Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(d, d);
    for (int b = 0; b < n; ++b) {
      const double p = 1 / (1 + std::exp(-w.dot(x.col(b))));
      g += (p - batch.preference(b)) * x.col(b);
      hess += p * (1 - p) * x.col(b) * x.col(b).transpose();
    }
    w -= hess.ldlt().solve(g);
  }
  const Eigen::VectorXd fitted = model.params().head(d).cast<double>();
  EXPECT_LT((fitted - w).norm(), 0.01 * w.norm()) << fitted.transpose() << " vs " << w.transpose();
}

double Spearman(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<size_t> order(v.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return v[i] < v[j]; });
    std::vector<double> r(v.size());
    for (size_t k = 0; k < order.size(); ++k) r[order[k]] = static_cast<double>(k);
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double mean = (a.size() - 1) / 2.0;
  double num = 0, den = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    num += (ra[i] - mean) * (rb[i] - mean);
    den += (ra[i] - mean) * (ra[i] - mean);
  }
  return num / den;
}

class OrderingRecoveryTest : public ::testing::Test {
 protected:
  static constexpr int kDim = 6, kStates = 3000, kHeldOut = 500;
  void SetUp() override {
    states_ = Gaussian(kDim, kStates + kHeldOut, 11);
    w_ = Eigen::VectorXd::LinSpaced(kDim, -1.0, 1.5);
    std::vector<uint64_t> ids;
    for (int i = 0; i < kStates; ++i) ids.push_back(static_cast<uint64_t>(i));
    dataset_ = std::move(ComparisonDataset::Open("", kDim)).value();
    ASSERT_TRUE(dataset_->AddStates(ids, states_.leftCols(kStates)).ok());
  }
  double Reward(int i) const { return w_.dot(states_.col(i)); }

  // trains a reward model on the dataset and returns Spearman on the held-out states
  double FitAndScore() {
    RewardModelConfig config;
    config.hidden = {64, 64};
    RewardModel model(kDim, config, 3);
    RewardFitter fitter(&model, dataset_.get(), 256, 4);
    auto stats = fitter.Fit(1500);
    EXPECT_TRUE(stats.ok()) << stats.status().ToString();
    EXPECT_LT(stats->last_loss, stats->first_loss);
    const MatX<float> held = states_.rightCols(kHeldOut).cast<float>();
    VecX<float> predicted;
    model.Predict(held, &predicted);
    std::vector<double> truth, guess;
    for (int i = 0; i < kHeldOut; ++i) {
      truth.push_back(Reward(kStates + i));
      guess.push_back(predicted(i));
    }
    const double rho = Spearman(truth, guess);
    std::printf("held-out Spearman %.4f (%.0f implied comparisons)\n", rho,
                stats->implied_comparisons);
    return rho;
  }

  Eigen::MatrixXd states_;
  Eigen::VectorXd w_;
  std::unique_ptr<ComparisonDataset> dataset_;
};

// four rankings of five clusters of 30 states around equally spaced reward targets
TEST_F(OrderingRecoveryTest, FromClusterRankings) {
  std::mt19937_64 rng(12);
  for (uint32_t round = 0; round < 4; ++round) {
    std::vector<int> subset(kStates);
    std::iota(subset.begin(), subset.end(), 0);
    std::shuffle(subset.begin(), subset.end(), rng);
    subset.resize(600);
    std::sort(subset.begin(), subset.end(), [&](int a, int b) { return Reward(a) < Reward(b); });
    ClusterRanking ranking;
    ranking.iteration = round;
    ranking.labeler_id = "test";
    for (int m = 0; m < 5; ++m) {
      const size_t center = 30 + m * (600 - 60) / 4;  // equally spaced in rank
      std::vector<uint64_t> cluster;
      for (size_t k = center - 15; k < center + 15; ++k) cluster.push_back(subset[k]);
      ranking.clusters.push_back(cluster);
    }
    ASSERT_TRUE(dataset_->AddRanking(ranking).ok());
  }
  EXPECT_GE(FitAndScore(), 0.95);
}

TEST_F(OrderingRecoveryTest, FromDrlhpPairs) {
  std::vector<LabeledState> labeled;
  for (int i = 0; i < kStates; ++i) labeled.push_back({static_cast<uint64_t>(i), Reward(i)});
  std::mt19937_64 rng(13);
  auto pairs = DrlhpLabel(labeled, 4000, {}, 3.0, 0, "drlhp", &rng);
  ASSERT_TRUE(pairs.ok());
  ASSERT_TRUE(dataset_->AddComparisons(*pairs).ok());
  EXPECT_GE(FitAndScore(), 0.95);
}

// as PPO's reward source the model gives its own predictions for the states reached
TEST(RewardModelTest, PlugsIntoPpoAsTheRewardSource) {
  RewardModelConfig config;
  config.hidden = {16};
  RewardModel model(4, config, 1);
  RewardModelSource source(&model);
  const Eigen::MatrixXd next_obs = Gaussian(4, 7, 2);
  Eigen::VectorXd rewards;
  source.Rewards(next_obs, &rewards);
  VecX<float> direct;
  model.Predict(next_obs.cast<float>(), &direct);
  ASSERT_EQ(rewards.size(), 7);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(rewards(i), static_cast<double>(direct(i)));
  EXPECT_STREQ(source.name(), "reward_model");
}

TEST(RewardModelTest, WeightsMessageRoundTripAndRejection) {
  RewardModelConfig config;
  config.hidden = {8};
  RewardModel a(5, config, 1), b(5, config, 2);
  a.SetInputStatistics(Gaussian(5, 20, 3, 3.0));
  const msg::RewardModelWeights m = a.ToMessage(4, 2);
  EXPECT_EQ(m.version(), 4u);
  ASSERT_TRUE(b.FromMessage(m).ok());
  EXPECT_TRUE(b.params() == a.params());
  EXPECT_TRUE(b.input_std() == a.input_std());
  msg::RewardModelWeights bad = m;
  bad.params().pop_back();
  EXPECT_FALSE(b.FromMessage(bad).ok());
  bad = m;
  bad.input_std()[0] = 0;
  EXPECT_FALSE(b.FromMessage(bad).ok());
  RewardModel other_shape(5, RewardModelConfig{}, 1);
  EXPECT_FALSE(other_shape.FromMessage(m).ok());
  EXPECT_EQ(a.embedding_dim(), 8);
}

TEST(RewardAgreementTest, CountsOrderedPairsOverallAndInTheTopQuarter) {
  // oracle 0..7; the prediction orders the bottom six right and swaps the top two
  const std::vector<double> oracle = {0, 1, 2, 3, 4, 5, 6, 7};
  std::vector<double> predicted = {0, 1, 2, 3, 4, 5, 7, 6};
  RewardAgreement a = MeasureAgreement(predicted, oracle);
  EXPECT_DOUBLE_EQ(a.all, 27.0 / 28.0);
  EXPECT_DOUBLE_EQ(a.top_quarter, 0.0);  // the top quarter is {7, 6}: its one pair is swapped
  predicted = oracle;
  a = MeasureAgreement(predicted, oracle);
  EXPECT_DOUBLE_EQ(a.all, 1.0);
  EXPECT_DOUBLE_EQ(a.top_quarter, 1.0);
  // ties in the oracle are not pairs; a constant prediction agrees with none
  a = MeasureAgreement(std::vector<double>(8, 1.0), oracle);
  EXPECT_DOUBLE_EQ(a.all, 0.0);
  a = MeasureAgreement({1, 2}, {3, 3});
  EXPECT_TRUE(std::isnan(a.all));
}

}  // namespace
}  // namespace clrvis
