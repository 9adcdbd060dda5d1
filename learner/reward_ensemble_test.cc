// The reward ensemble: one member is the single model as before, bit for bit; more are fitted
// each on its own bootstrap of the comparisons (an entry keeps its count as the dataset grows),
// their mean is r_hat, and the weights carry every member.
#include "learner/reward_ensemble.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "core/nn/testing.h"
#include "learner/pair_sampler.h"

namespace clrvis {
namespace {

class RewardEnsembleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.hidden = {8};
    config_.batch_size = 16;
    config_.initial_steps = 30;
    config_.steps_per_round = 10;
    dataset_ = std::move(ComparisonDataset::Open("", 3)).value();
    ids_.resize(40);
    std::iota(ids_.begin(), ids_.end(), 1);
    states_ = nn::testing::Gaussian(3, 40, 2);
    ASSERT_TRUE(dataset_->AddStates(ids_, states_).ok());
  }
  // `count` comparisons of round `round`: the state with the larger first coordinate preferred
  void Compare(uint32_t round, int count) {
    ComparisonSet set;
    set.round = round;
    set.labeler_id = "drlhp";
    std::mt19937_64 rng(round + 1);
    for (int k = 0; k < count; ++k) {
      const size_t a = rng() % 40, b = (a + 1 + rng() % 39) % 40;
      set.pairs.push_back({ids_[a], ids_[b], states_(0, a) > states_(0, b) ? 1.f : 0.f});
    }
    ASSERT_TRUE(dataset_->AddComparisons(set).ok());
  }
  nn::MatX<float> Batch() const { return states_.cast<float>(); }

  RewardModelConfig config_;
  std::unique_ptr<ComparisonDataset> dataset_;
  std::vector<uint64_t> ids_;
  Eigen::MatrixXd states_;
};

TEST_F(RewardEnsembleTest, OneMemberIsTheSingleModelBitForBit) {
  Compare(0, 50);
  const uint64_t seed = 77;
  RewardEnsemble ensemble(3, config_, dataset_.get(), seed);
  RewardModel model(3, config_, seed ^ 0x7265776172640000ull);  // the loop's seeds before
  RewardFitter fitter(&model, dataset_.get(), config_.batch_size, seed ^ 0xf17ull);
  ASSERT_TRUE(ensemble.Fit().ok());
  ASSERT_TRUE(fitter.Fit(config_.initial_steps).ok());
  Compare(1, 30);
  ASSERT_TRUE(ensemble.Fit().ok());
  ASSERT_TRUE(fitter.Fit(config_.steps_per_round).ok());
  EXPECT_TRUE(ensemble.member(0).params() == model.params());
  nn::VecX<float> a, b;
  ensemble.Predict(Batch(), &a);
  model.Predict(Batch(), &b);
  EXPECT_TRUE(a == b);
  EXPECT_TRUE(ensemble.Weights(3, 1).member_params.empty());
}

TEST_F(RewardEnsembleTest, MembersFitTheirOwnBootstrapsAndTheirMeanIsTheReward) {
  Compare(0, 200);
  config_.ensemble = 3;
  config_.initial_steps = 400;
  config_.learning_rate = 3e-3;
  RewardEnsemble ensemble(3, config_, dataset_.get(), 77);
  auto fit = ensemble.Fit();
  ASSERT_TRUE(fit.ok()) << fit.status().ToString();
  EXPECT_EQ(fit->steps, 3 * config_.initial_steps);  // every member's
  EXPECT_FALSE(ensemble.member(0).params() == ensemble.member(1).params());
  EXPECT_FALSE(ensemble.member(1).params() == ensemble.member(2).params());
  nn::VecX<float> mean, r;
  ensemble.Predict(Batch(), &mean);
  nn::VecX<float> sum = nn::VecX<float>::Zero(40);
  for (int k = 0; k < 3; ++k) {
    ensemble.member(k).Predict(Batch(), &r);
    sum += r;
  }
  EXPECT_LT((mean - sum / 3.f).cwiseAbs().maxCoeff(), 1e-6f);
  // every member learnt the order: the first coordinate's
  for (int k = 0; k < 3; ++k) {
    ensemble.member(k).Predict(Batch(), &r);
    double agree = 0, pairs = 0;
    for (int i = 0; i < 40; ++i) {
      for (int j = 0; j < i; ++j) {
        agree += (r(i) > r(j)) == (states_(0, i) > states_(0, j));
        ++pairs;
      }
    }
    EXPECT_GT(agree / pairs, 0.8) << "member " << k;
  }
  // the weights carry every member, member k's alone back out
  const RewardNetWeights w = ensemble.Weights(5, 0);
  ASSERT_TRUE(w.Validate().ok()) << w.Validate().ToString();
  EXPECT_EQ(w.members(), 3);
  for (int k = 0; k < 3; ++k) {
    const RewardNetWeights member = w.Member(k);
    EXPECT_TRUE(member.member_params.empty());
    const nn::VecX<float>& p = ensemble.member(k).params();
    EXPECT_EQ(member.params, std::vector<float>(p.data(), p.data() + p.size())) << k;
  }
  RewardNetWeights bad = w;
  bad.member_params.pop_back();
  EXPECT_FALSE(bad.Validate().ok());
}

// An entry keeps its bootstrap count as the dataset grows; without a seed, no bootstrap
TEST_F(RewardEnsembleTest, ABootstrapCountStaysWithItsEntry) {
  Compare(0, 30);
  EXPECT_EQ(PairSampler(dataset_.get()).EntryWeights(), std::vector<double>(30, 1.0));
  PairSampler boot(dataset_.get(), 1234);
  const std::vector<double> before = boot.EntryWeights();
  ASSERT_EQ(before.size(), 30u);
  int zeros = 0, many = 0;
  for (double w : before) {
    EXPECT_EQ(w, std::floor(w));  // whole Poisson counts
    zeros += w == 0;
    many += w >= 2;
  }
  EXPECT_GT(zeros, 0);  // P(no zero of 30 Poisson(1) draws) = (1 - 1/e)^30: never
  EXPECT_GT(many, 0);
  Compare(1, 20);
  boot.Refresh();
  const std::vector<double> after = boot.EntryWeights();
  ASSERT_EQ(after.size(), 50u);
  EXPECT_EQ(std::vector<double>(after.begin(), after.begin() + 30), before);
  EXPECT_NE(PairSampler(dataset_.get(), 99).EntryWeights(), after);  // another member's
}

}  // namespace
}  // namespace clrvis
