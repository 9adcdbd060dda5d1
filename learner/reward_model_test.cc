// The Bradley-Terry reward model: loss and gradient against an independent double-precision
// computation; a linear model agrees with logistic regression on state differences; its
// weights and checkpoint part round-trip. (Recovering a known reward's ordering from rankings
// and DRLHP pairs: tests/reward_recovery_test.cc.)
#include "learner/reward_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>

#include "core/nn/testing.h"
#include "core/thread_pool.h"
#include "learner/comparison_dataset.h"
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

// A batch of several shards (kShardPairs each, the last shorter) is the same mean loss and
// gradient, and a fit is the same bits whether its shards run on 1, 2 or 3 threads.
TEST(RewardModelTest, ShardedFitIsTheSameBitsOnAnyNumberOfThreads) {
  RewardModelConfig config;
  config.hidden = {16, 16};
  const int n = 2 * RewardModel::kShardPairs + 17;
  PairBatch batch;
  batch.first = Gaussian(4, n, 3).cast<float>();
  batch.second = Gaussian(4, n, 4).cast<float>();
  batch.preference = (Gaussian(n, 1, 5).array() > 0).cast<float>();
  RewardModel reference(4, config, 1);
  reference.SetInputStatistics(Gaussian(4, 50, 2));
  VecX<float> grad = VecX<float>::Zero(reference.params().size());
  const double loss = reference.LossAndGradient(reference.params().data(), batch, grad.data());
  EXPECT_NEAR(loss, DirectLoss(reference, reference.params().cast<double>(), batch), 1e-5);
  std::vector<VecX<float>> fitted;
  for (int threads : {0, 1, 2, 3}) {  // 0: no pool at all
    ThreadPool pool(std::max(threads, 1));
    RewardModel model(4, config, 1);
    model.SetInputStatistics(Gaussian(4, 50, 2));
    if (threads > 0) model.set_pool(&pool);
    for (int step = 0; step < 5; ++step) model.TrainStep(batch);
    fitted.push_back(model.params());
  }
  for (size_t k = 1; k < fitted.size(); ++k) {
    EXPECT_EQ(std::memcmp(fitted[0].data(), fitted[k].data(), sizeof(float) * fitted[0].size()), 0)
        << "fit " << k;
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

TEST(RewardModelTest, WeightsRoundTripAndRejection) {
  RewardModelConfig config;
  config.hidden = {8};
  RewardModel a(5, config, 1), b(5, config, 2);
  a.SetInputStatistics(Gaussian(5, 20, 3, 3.0));
  const RewardNetWeights w = a.Weights(4, 2);
  EXPECT_EQ(w.version, 4u);
  EXPECT_EQ(w.round, 2u);
  ASSERT_TRUE(b.Load(w).ok());
  EXPECT_TRUE(b.params() == a.params());
  EXPECT_TRUE(b.input_std() == a.input_std());
  RewardNetWeights bad = w;
  bad.params.pop_back();
  EXPECT_FALSE(b.Load(bad).ok());
  bad = w;
  bad.input_std[0] = 0;
  EXPECT_FALSE(b.Load(bad).ok());
  RewardModel other_shape(5, RewardModelConfig{}, 1);
  EXPECT_FALSE(other_shape.Load(w).ok());
  EXPECT_EQ(a.embedding_dim(), 8);
}

// the checkpoint part holds everything a resumed fit needs; a cut one changes nothing
TEST(RewardModelTest, CheckpointPartRoundTrips) {
  RewardModelConfig config;
  config.hidden = {8};
  RewardModel a(5, config, 1), b(5, config, 2);
  a.SetInputStatistics(Gaussian(5, 20, 3, 3.0));
  PairBatch batch;
  batch.first = Gaussian(5, 16, 4).cast<float>();
  batch.second = Gaussian(5, 16, 5).cast<float>();
  batch.preference = VecX<float>::Ones(16);
  a.TrainStep(batch);
  BinaryWriter w;
  a.SaveTo(&w);
  BinaryReader r(w.bytes(), "part");
  ASSERT_TRUE(b.LoadFrom(&r).ok());
  EXPECT_TRUE(r.at_end());
  EXPECT_TRUE(b.params() == a.params());
  EXPECT_TRUE(b.input_mean() == a.input_mean());
  EXPECT_EQ(b.adam().step(), a.adam().step());
  EXPECT_TRUE(b.adam().m() == a.adam().m());
  // the same step on both gives the same parameters
  a.TrainStep(batch);
  b.TrainStep(batch);
  EXPECT_TRUE(b.params() == a.params());

  RewardModel c(5, config, 3);
  const VecX<float> before = c.params();
  std::vector<uint8_t> cut = w.bytes();
  cut.resize(cut.size() / 2);
  BinaryReader short_reader(cut, "cut");
  EXPECT_FALSE(c.LoadFrom(&short_reader).ok());
  EXPECT_TRUE(c.params() == before);
}

// DRLHP's schedule (the paper's Table 1): an epoch is ceil(comparisons / batch) minibatches
// over the comparisons there are at the time of the fit
TEST(RewardFitterTest, EpochsArePassesOverTheComparisons) {
  RewardModelConfig config;
  config.hidden = {8};
  RewardModel model(3, config, 1);
  auto dataset = std::move(ComparisonDataset::Open("", 3)).value();
  std::vector<uint64_t> ids(40);
  std::iota(ids.begin(), ids.end(), 1);
  ASSERT_TRUE(dataset->AddStates(ids, Gaussian(3, 40, 2)).ok());  // obs_dim x n
  auto compare = [&](uint32_t round, int count) {
    ComparisonSet set;
    set.round = round;
    set.labeler_id = "drlhp";
    for (int k = 0; k < count; ++k) {
      set.pairs.push_back({ids[k % 40], ids[(k + 1 + round) % 40], k % 2 ? 1.f : 0.f});
    }
    ASSERT_TRUE(dataset->AddComparisons(set).ok());
  };
  RewardFitter fitter(&model, dataset.get(), 50, 3);
  compare(0, 25);  // 25 comparisons: one minibatch an epoch
  auto first = fitter.FitEpochs(200);
  ASSERT_TRUE(first.ok()) << first.status().message();
  EXPECT_EQ(first->steps, 200);
  EXPECT_LT(first->last_loss, first->first_loss);
  compare(1, 101);  // 126: three minibatches an epoch
  auto second = fitter.FitEpochs(2);
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->steps, 6);
  // an absurd count is an error, not a loop of years
  EXPECT_FALSE(fitter.FitEpochs(100000000).ok());
  // the config names the schedule
  config.schedule = "passes";
  const Status bad = config.Validate("r.yaml");
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("reward_model.schedule"), std::string::npos) << bad.message();
  config.schedule = "epochs";
  config.initial_epochs = -1;
  EXPECT_FALSE(config.Validate("r.yaml").ok());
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
