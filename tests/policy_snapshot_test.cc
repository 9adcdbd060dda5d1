#include "core/nn/policy_snapshot.h"

#include <gtest/gtest.h>

#include <cmath>

#include "actors/env.h"
#include "core/dds/weights_msg.h"
#include "learner/ppo_trainer.h"

namespace clrvis {
namespace {

// a Reacher policy after one PPO update, so weights and statistics are not at their init
class PolicySnapshotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    TrainerOptions o;
    o.env = "reacher";
    o.ppo.n_steps = 128;
    o.ppo.batch_size = 32;
    o.total_steps = 256;
    trainer_ = std::move(PpoTrainer::Create(o, EnvFactory(o.env), &reward_)).value();
    UpdateLog log;
    ASSERT_TRUE(trainer_->Iterate(&log).ok());
  }
  PolicySnapshot TrainedSnapshot() { return trainer_->Policy(7); }

  OracleRewardSource reward_{*FindTask("reacher")};
  std::unique_ptr<PpoTrainer> trainer_;
};

// message conversion round trip: nothing lost, nothing changed
TEST_F(PolicySnapshotTest, MessageRoundTrip) {
  const PolicySnapshot s = TrainedSnapshot();
  ASSERT_TRUE(s.Validate().ok());
  auto back = FromMessage(ToMessage(s));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->version, 7u);
  EXPECT_EQ(back->env, "reacher");
  EXPECT_EQ(back->hidden, s.hidden);
  EXPECT_EQ(back->params, s.params);
  EXPECT_EQ(back->obs_mean, s.obs_mean);
  EXPECT_EQ(back->obs_var, s.obs_var);
  EXPECT_EQ(back->obs_count, s.obs_count);
  EXPECT_EQ(back->normalize_obs, s.normalize_obs);
}

// an actor acting from the received weights acts exactly as the learner's policy
TEST_F(PolicySnapshotTest, SnapshotPolicyActsAsTheTrainer) {
  PpoTrainer* trainer = trainer_.get();
  const PolicySnapshot s = TrainedSnapshot();
  SnapshotPolicy policy(*FromMessage(ToMessage(s)));
  auto env = std::move(Env::Create("reacher")).value();
  ASSERT_TRUE(env->Reset(3).ok());
  double a[2], b[2];
  policy.Mean(env->obs(), a);
  trainer->MeanAction(env->obs(), b);
  EXPECT_EQ(a[0], b[0]);
  EXPECT_EQ(a[1], b[1]);
  StreamRng rng(1);
  const double logp = policy.Sample(env->obs(), &rng, a);
  EXPECT_TRUE(std::isfinite(logp));
}

// malformed weights are rejected, naming what is wrong
TEST_F(PolicySnapshotTest, MalformedMessagesAreRejected) {
  const msg::PolicyWeights good = ToMessage(TrainedSnapshot());
  msg::PolicyWeights m = good;
  m.params().pop_back();
  EXPECT_NE(FromMessage(m).status().message().find("parameters"), std::string::npos);
  m = good;
  m.activation("sigmoid");
  EXPECT_FALSE(FromMessage(m).ok());
  m = good;
  m.obs_dim(1u << 30);
  EXPECT_NE(FromMessage(m).status().message().find("implausible"), std::string::npos);
  m = good;
  m.params()[0] = std::nanf("");
  EXPECT_NE(FromMessage(m).status().message().find("non-finite"), std::string::npos);
  m = good;
  m.obs_norm().var().pop_back();
  EXPECT_FALSE(FromMessage(m).ok());
}

}  // namespace
}  // namespace clrvis
