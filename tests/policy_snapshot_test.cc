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

// A shape whose parameter count overflows 32 bits (65536 x 65536 is 2^32, which an int count
// wraps to a small number): refused on its size, before anything reads the parameters.
TEST_F(PolicySnapshotTest, AShapeTooLargeToCountIsRefused) {
  PolicySnapshot s = TrainedSnapshot();
  s.hidden = {65536, 65536};
  nn::MlpSpec wrapped = s.ActorSpec();
  int32_t count32 = 0;  // what the count was in int arithmetic (wrapping, done unsigned here)
  for (int l = 0; l < wrapped.num_layers(); ++l) {
    count32 = static_cast<int32_t>(static_cast<uint32_t>(count32) +
                                   static_cast<uint32_t>(wrapped.out_of(l)) *
                                       static_cast<uint32_t>(wrapped.in_of(l)) +
                                   static_cast<uint32_t>(wrapped.out_of(l)));
  }
  ASSERT_GT(count32, 0);
  ASSERT_LT(count32, 1 << 20);  // small: a buffer of it once passed the size check
  s.params.assign(static_cast<size_t>(count32) + s.act_dim, 0.5f);
  const Status v = s.Validate();
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.message().find("parameters: at most"), std::string::npos) << v.ToString();
  EXPECT_GT(wrapped.NumParams(), int64_t{1} << 32);
  EXPECT_FALSE(FromMessage(ToMessage(s)).ok());
}

}  // namespace
}  // namespace clrvis
