// Reward learning recovers the ordering of a known reward, from cluster rankings (as the
// simulated CLRVis human gives them) and from DRLHP's single-state comparisons
// (labeler/drlhp.h): the learner's reward model and fitter fed the labelers' feedback.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <random>

#include "core/nn/testing.h"
#include "labeler/drlhp.h"
#include "learner/comparison_dataset.h"
#include "learner/reward_learning.h"
#include "learner/reward_model.h"

namespace clrvis {
namespace {

using nn::MatX;
using nn::VecX;
using nn::testing::Gaussian;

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
    ranking.round = round;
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

}  // namespace
}  // namespace clrvis
