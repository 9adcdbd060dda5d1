// The learner's checkpoint: what is saved comes back (PPO, the reward model's members and fitters,
// the loop's position), and a file that is not a checkpoint, is cut short, or is at a round the run
// does not have is refused with the file's name.
#include "learner/learner_checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

namespace clrvis {
namespace {

class LearnerCheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = ::testing::TempDir() + "/learner_" + std::to_string(getpid()) + ".ckpt";
    PpoLearnerOptions po;
    po.env = "reacher";
    po.ppo.n_steps = 64;
    po.ppo.batch_size = 32;
    po.ppo.hidden = {8};
    po.total_steps = 640;
    ppo_ = std::move(PpoLearner::Create(po)).value();
    rc_.hidden = {8};
    rc_.batch_size = 16;
    dataset_ = std::move(ComparisonDataset::Open("", 11)).value();
    reward_ = std::make_unique<RewardEnsemble>(11, rc_, dataset_.get(), 1);
  }
  LearnerState State(LoopPosition* p) { return {ppo_.get(), reward_.get(), p}; }
  RewardModel* model() { return &reward_->member(0); }

  std::string path_;
  RewardModelConfig rc_;
  std::unique_ptr<PpoLearner> ppo_;
  std::unique_ptr<ComparisonDataset> dataset_;
  std::unique_ptr<RewardEnsemble> reward_;
};

TEST_F(LearnerCheckpointTest, WhatIsSavedComesBack) {
  LoopPosition p;
  p.phase = LoopPhase::kTraining;
  p.round = 2;
  p.steps_in_phase = 128;
  p.reward_version = 3;
  p.recent_returns = {-3, -2.5};
  p.fit_agreement = {0.75, 0.5};
  p.heldout_agreement = {0.625, NAN};
  p.curve_rows = 9;
  p.metrics_rows = 2;
  model()->params()(0) = 0.5f;
  ASSERT_TRUE(SaveLearnerCheckpoint(path_, State(&p)).ok());
  model()->params()(0) = -1.f;
  LoopPosition back;
  ASSERT_TRUE(LoadLearnerCheckpoint(path_, 4, State(&back)).ok());
  EXPECT_EQ(back.phase, LoopPhase::kTraining);
  EXPECT_EQ(back.round, 2);
  EXPECT_EQ(back.steps_in_phase, 128);
  EXPECT_EQ(back.reward_version, 3u);
  EXPECT_EQ(back.recent_returns, p.recent_returns);
  EXPECT_EQ(back.fit_agreement.all, 0.75);
  EXPECT_EQ(back.fit_agreement.top_quarter, 0.5);
  EXPECT_EQ(back.heldout_agreement.all, 0.625);
  EXPECT_TRUE(std::isnan(back.heldout_agreement.top_quarter));
  EXPECT_EQ(back.curve_rows, 9u);
  EXPECT_EQ(back.metrics_rows, 2u);
  EXPECT_EQ(model()->params()(0), 0.5f);
}

// every member of an ensemble comes back, and a checkpoint of another size is refused
TEST_F(LearnerCheckpointTest, EveryMemberOfAnEnsembleComesBack) {
  rc_.ensemble = 3;
  reward_ = std::make_unique<RewardEnsemble>(11, rc_, dataset_.get(), 1);
  for (int k = 0; k < 3; ++k) reward_->member(k).params()(1) = 0.25f * (k + 1);
  LoopPosition p;
  ASSERT_TRUE(SaveLearnerCheckpoint(path_, State(&p)).ok());
  for (int k = 0; k < 3; ++k) reward_->member(k).params()(1) = 0;
  LoopPosition back;
  ASSERT_TRUE(LoadLearnerCheckpoint(path_, 4, State(&back)).ok());
  for (int k = 0; k < 3; ++k) EXPECT_EQ(reward_->member(k).params()(1), 0.25f * (k + 1));
  rc_.ensemble = 2;
  reward_ = std::make_unique<RewardEnsemble>(11, rc_, dataset_.get(), 1);
  const Status other = LoadLearnerCheckpoint(path_, 4, State(&back));
  EXPECT_NE(other.message().find("3 members, the config's reward_model.ensemble 2"),
            std::string::npos)
      << other.ToString();
}

TEST_F(LearnerCheckpointTest, BadFilesAreRefused) {
  LoopPosition p;
  p.round = 3;
  ASSERT_TRUE(SaveLearnerCheckpoint(path_, State(&p)).ok());
  LoopPosition back;
  // a run with fewer rounds than the checkpoint's round
  EXPECT_NE(LoadLearnerCheckpoint(path_, 3, State(&back)).message().find("round 3"),
            std::string::npos);
  std::ifstream in(path_, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = path_ + ".cut";
  for (size_t keep : {size_t{0}, size_t{12}, bytes.size() / 2, bytes.size() - 1}) {
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
    const Status s = LoadLearnerCheckpoint(cut, 8, State(&back));
    EXPECT_FALSE(s.ok()) << keep;
    EXPECT_NE(s.message().find(cut), std::string::npos) << s.ToString();
  }
  // a byte after the end: the file no longer ends in its checksum
  std::ofstream(cut, std::ios::binary) << bytes << "x";
  EXPECT_EQ(LoadLearnerCheckpoint(cut, 8, State(&back)).code(), StatusCode::kDataLoss);
  EXPECT_NE(LoadLearnerCheckpoint(cut, 8, State(&back)).message().find("checksum"),
            std::string::npos);
  EXPECT_EQ(LoadLearnerCheckpoint(path_ + ".none", 8, State(&back)).code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace clrvis
