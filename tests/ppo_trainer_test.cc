// PpoTrainer on MuJoCo's Reacher (actors/env.h): a checkpoint continues bit for bit; bad
// checkpoints change nothing; the training reward comes only from the RewardSource.
#include "learner/ppo_trainer.h"

#include <gtest/gtest.h>

#include <fstream>

#include "actors/env.h"

namespace clrvis {
namespace {

TrainerOptions SmallReacher() {
  TrainerOptions o;
  o.env = "reacher";
  o.seed = 5;
  o.ppo.n_envs = 2;
  o.ppo.n_steps = 64;  // episodes of 50 end mid-rollout: truncation inside the buffer
  o.ppo.batch_size = 32;
  o.ppo.n_epochs = 2;
  o.ppo.anneal_lr = true;
  o.ppo.clip_vloss = true;
  o.total_steps = 5 * 128;
  return o;
}

std::unique_ptr<PpoTrainer> Make(const TrainerOptions& o, RewardSource* reward) {
  auto t = PpoTrainer::Create(o, EnvFactory(o.env), reward);
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  return std::move(t).value();
}

void RunUpdates(PpoTrainer* t, int updates, std::vector<double>* returns = nullptr) {
  UpdateLog log;
  for (int i = 0; i < updates; ++i) {
    ASSERT_TRUE(t->Iterate(&log).ok());
    if (returns != nullptr) {
      for (const auto& e : log.episodes) returns->push_back(e.oracle_return);
    }
  }
}

TEST(PpoTrainerTest, RestoredRunContinuesBitForBit) {
  const TrainerOptions o = SmallReacher();
  OracleRewardSource reward(*FindTask("reacher"));
  auto straight = Make(o, &reward);
  std::vector<double> straight_returns;
  RunUpdates(straight.get(), 5, &straight_returns);
  EXPECT_TRUE(straight->done());

  auto first = Make(o, &reward);
  std::vector<double> resumed_returns;
  RunUpdates(first.get(), 2, &resumed_returns);
  const std::string path = ::testing::TempDir() + "/trainer.ckpt";
  ASSERT_TRUE(first->Save(path).ok());
  first.reset();  // the first process is gone

  auto second = Make(o, &reward);
  ASSERT_TRUE(second->Load(path).ok());
  EXPECT_EQ(second->update(), 2);
  RunUpdates(second.get(), 3, &resumed_returns);
  EXPECT_TRUE(second->params() == straight->params());  // bit for bit
  ASSERT_EQ(resumed_returns.size(), straight_returns.size());
  for (size_t i = 0; i < resumed_returns.size(); ++i) {
    EXPECT_EQ(resumed_returns[i], straight_returns[i]) << "episode " << i;
  }
  EXPECT_EQ(second->global_step(), straight->global_step());
}

TEST(PpoTrainerTest, BadCheckpointIsRejectedAndChangesNothing) {
  const TrainerOptions o = SmallReacher();
  OracleRewardSource reward(*FindTask("reacher"));
  auto t = Make(o, &reward);
  RunUpdates(t.get(), 1);
  const std::string good = ::testing::TempDir() + "/good.ckpt";
  ASSERT_TRUE(t->Save(good).ok());
  const nn::VecX<float> before = t->params();

  // truncated: every prefix of the file is refused with the file's name
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = ::testing::TempDir() + "/cut.ckpt";
  for (size_t keep : {size_t{0}, size_t{8}, size_t{100}, bytes.size() / 2, bytes.size() - 1}) {
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
    const Status s = t->Load(cut);
    EXPECT_FALSE(s.ok()) << keep;
    EXPECT_NE(s.message().find(cut), std::string::npos) << s.message();
  }
  // one bit flipped inside (a bad sector, not a short write): the checksum says so
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  std::ofstream(cut, std::ios::binary | std::ios::trunc) << flipped;
  const Status damaged = t->Load(cut);
  EXPECT_EQ(damaged.code(), StatusCode::kDataLoss) << damaged.ToString();
  EXPECT_NE(damaged.message().find("does not match its checksum"), std::string::npos);
  EXPECT_TRUE(t->params() == before);
  EXPECT_EQ(t->update(), 1);
  EXPECT_EQ(t->Load("/nonexistent.ckpt").code(), StatusCode::kNotFound);

  // another environment's checkpoint
  TrainerOptions other = o;
  other.env = "swimmer";
  OracleRewardSource swimmer_reward(*FindTask("swimmer"));
  auto s = Make(other, &swimmer_reward);
  const Status wrong = s->Load(good);
  EXPECT_EQ(wrong.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(wrong.message().find("reacher"), std::string::npos);
}

// a reward source that pays nothing: training differs from the oracle run, so PPO learns from
// the RewardSource and nothing else; the oracle is still logged for evaluation
class ZeroReward : public RewardSource {
 public:
  void Rewards(const Eigen::MatrixXd& next_obs, Eigen::VectorXd* rewards) override {
    rewards->setZero(next_obs.cols());
  }
  const char* name() const override { return "zero"; }
};

TEST(PpoTrainerTest, TrainingRewardComesFromTheRewardSource) {
  const TrainerOptions o = SmallReacher();
  OracleRewardSource oracle(*FindTask("reacher"));
  ZeroReward zero;
  auto a = Make(o, &oracle);
  auto b = Make(o, &zero);
  UpdateLog la, lb;
  ASSERT_TRUE(a->Iterate(&la).ok());
  ASSERT_TRUE(b->Iterate(&lb).ok());
  EXPECT_FALSE(a->params() == b->params());
  ASSERT_FALSE(lb.episodes.empty());
  // same seed, same first rollout: the logged oracle returns agree, the training ones do not
  EXPECT_EQ(la.episodes[0].oracle_return, lb.episodes[0].oracle_return);
  EXPECT_EQ(lb.episodes[0].train_return, 0.0);
  EXPECT_EQ(la.episodes[0].train_return, la.episodes[0].oracle_return);
}

TEST(PpoTrainerTest, OptionsAreValidated) {
  TrainerOptions o = SmallReacher();
  OracleRewardSource reward(*FindTask("reacher"));
  o.ppo.batch_size = 1000;  // more than a rollout holds
  EXPECT_EQ(PpoTrainer::Create(o, EnvFactory("reacher"), &reward).status().code(),
            StatusCode::kInvalidArgument);
  o = SmallReacher();
  o.total_steps = 10;
  EXPECT_EQ(PpoTrainer::Create(o, EnvFactory("reacher"), &reward).status().code(),
            StatusCode::kInvalidArgument);
  o = SmallReacher();
  o.env = "ant";
  EXPECT_EQ(PpoTrainer::Create(o, EnvFactory("reacher"), &reward).status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace clrvis
