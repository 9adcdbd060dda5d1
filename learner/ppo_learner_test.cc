// PpoLearner, the learner half of distributed PPO, fed chunks the way actors make them (an Env
// stepped by a SnapshotPolicy of the learner's current weights): it takes exactly one rollout,
// refuses malformed chunks without change, never trains on the chunks' oracle rewards,
// resumes bit for bit from a checkpoint, and learns Reacher.
#include "learner/ppo_learner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "actors/env.h"

namespace clrvis {
namespace {

// An actor in miniature: one env, stepped with the learner's published policy.
class MiniActor {
 public:
  explicit MiniActor(uint64_t seed) : env_(std::move(Env::Create("reacher")).value()), rng_(seed) {
    EXPECT_TRUE(env_->Reset(seed).ok());
  }
  msg::RolloutChunk Chunk(const PolicySnapshot& policy, int steps) {
    SnapshotPolicy pi(policy);
    msg::RolloutChunk c;
    c.actor_id("mini");
    c.episode_step(static_cast<uint32_t>(env_->step_in_episode()));
    c.policy_version(policy.version);
    c.obs_dim(11);
    c.act_dim(2);
    c.steps(static_cast<uint32_t>(steps));
    double action[2];
    for (int t = 0; t < steps; ++t) {
      c.obs().insert(c.obs().end(), env_->obs(), env_->obs() + 11);
      c.log_probs().push_back(static_cast<float>(pi.Sample(env_->obs(), &rng_, action)));
      StepResult r;
      EXPECT_TRUE(env_->Step(action, &r).ok());
      c.next_obs().insert(c.next_obs().end(), env_->obs(), env_->obs() + 11);
      c.actions().push_back(static_cast<float>(action[0]));
      c.actions().push_back(static_cast<float>(action[1]));
      c.terminated().push_back(0);
      c.truncated().push_back(r.truncated ? 1 : 0);
      c.oracle_rewards().push_back(static_cast<float>(r.oracle_reward));
      if (r.truncated) {
        EXPECT_TRUE(env_->Reset().ok());
      }
    }
    return c;
  }

 private:
  std::unique_ptr<Env> env_;
  std::mt19937_64 rng_;
};

PpoLearnerOptions Options(int64_t total_steps = 512 * 20) {
  PpoLearnerOptions o;
  o.env = "reacher";
  o.ppo.n_envs = 1;
  o.ppo.n_steps = 512;
  o.ppo.batch_size = 64;
  o.ppo.n_epochs = 2;
  o.total_steps = total_steps;
  return o;
}

TEST(PpoLearnerTest, TakesExactlyOneRolloutAndRefusesMalformedChunks) {
  auto learner = std::move(PpoLearner::Create(Options())).value();
  MiniActor actor(1);
  msg::RolloutChunk c = actor.Chunk(learner->Policy(1), 300);
  msg::RolloutChunk bad = c;
  bad.log_probs().pop_back();
  EXPECT_FALSE(learner->AddChunk(bad).ok());
  bad = c;
  bad.obs()[5] = NAN;
  EXPECT_FALSE(learner->AddChunk(bad).ok());
  bad = c;
  bad.obs_dim(17);
  EXPECT_FALSE(learner->AddChunk(bad).ok());
  EXPECT_EQ(learner->needed(), 512);  // nothing of them was taken
  EXPECT_EQ(*learner->AddChunk(c), 300);
  EXPECT_EQ(*learner->AddChunk(actor.Chunk(learner->Policy(1), 300)), 212);  // trimmed
  EXPECT_TRUE(learner->ready());
  EXPECT_EQ(*learner->AddChunk(c), 0);
  OracleRewardSource oracle(*FindEnvSpec("reacher"));
  UpdateLog log;
  ASSERT_TRUE(learner->Update(&oracle, &log).ok());
  EXPECT_EQ(log.global_step, 512);
  EXPECT_EQ(learner->needed(), 512);
  // six whole 50-step episodes fit in 300 steps; the second chunk's first episode continues
  // the first chunk's, so its episodes are whole too
  EXPECT_EQ(log.episodes.size(), 10u);
  for (const auto& e : log.episodes) EXPECT_EQ(e.length, 50);
}

// The chunks' oracle rewards are for the log: scrambling them changes no trained weight.
TEST(PpoLearnerTest, NeverTrainsOnTheChunksOracleRewards) {
  auto a = std::move(PpoLearner::Create(Options())).value();
  auto b = std::move(PpoLearner::Create(Options())).value();
  MiniActor actor_a(3), actor_b(3);
  OracleRewardSource oracle(*FindEnvSpec("reacher"));
  std::mt19937 scramble(9);
  for (int u = 0; u < 3; ++u) {
    msg::RolloutChunk ca = actor_a.Chunk(a->Policy(u + 1), 512);
    msg::RolloutChunk cb = actor_b.Chunk(b->Policy(u + 1), 512);
    for (float& r : cb.oracle_rewards()) r = static_cast<float>(scramble() % 1000) - 500.f;
    ASSERT_TRUE(a->AddChunk(ca).ok());
    ASSERT_TRUE(b->AddChunk(cb).ok());
    UpdateLog la, lb;
    ASSERT_TRUE(a->Update(&oracle, &la).ok());
    ASSERT_TRUE(b->Update(&oracle, &lb).ok());
  }
  ASSERT_EQ(a->params().size(), b->params().size());
  for (Eigen::Index i = 0; i < a->params().size(); ++i) ASSERT_EQ(a->params()(i), b->params()(i));
}

TEST(PpoLearnerTest, ResumesBitForBitFromACheckpoint) {
  const std::string path = ::testing::TempDir() + "/ppo_learner.ckpt";
  auto original = std::move(PpoLearner::Create(Options())).value();
  MiniActor actor(5);
  OracleRewardSource oracle(*FindEnvSpec("reacher"));
  UpdateLog log;
  for (int u = 0; u < 2; ++u) {
    ASSERT_TRUE(original->AddChunk(actor.Chunk(original->Policy(u + 1), 512)).ok());
    ASSERT_TRUE(original->Update(&oracle, &log).ok());
  }
  ASSERT_TRUE(original->Save(path).ok());
  auto resumed = std::move(PpoLearner::Create(Options())).value();
  ASSERT_TRUE(resumed->Load(path).ok());
  EXPECT_EQ(resumed->update(), 2);
  const msg::RolloutChunk next = actor.Chunk(original->Policy(3), 512);
  for (auto* l : {original.get(), resumed.get()}) {
    ASSERT_TRUE(l->AddChunk(next).ok());
    ASSERT_TRUE(l->Update(&oracle, &log).ok());
  }
  for (Eigen::Index i = 0; i < original->params().size(); ++i) {
    ASSERT_EQ(original->params()(i), resumed->params()(i));
  }
  // a file of another shape changes nothing
  PpoLearnerOptions other = Options();
  other.ppo.hidden = {8};
  auto small = std::move(PpoLearner::Create(other)).value();
  const nn::VecX<float> before = small->params();
  EXPECT_FALSE(small->Load(path).ok());
  EXPECT_EQ(small->params(), before);
}

TEST(PpoLearnerTest, LearnsReacherFromChunks) {
  PpoLearnerOptions o = Options(100 * 512);
  o.ppo.gamma = 0.9;
  o.ppo.n_epochs = 5;
  o.ppo.batch_size = 32;
  o.ppo.learning_rate = 1e-3;
  auto learner = std::move(PpoLearner::Create(o)).value();
  MiniActor a(7), b(8);
  OracleRewardSource oracle(*FindEnvSpec("reacher"));
  double first = 0, last = 0;
  int n_first = 0, n_last = 0;
  for (int u = 0; u < 100; ++u) {
    const PolicySnapshot policy = learner->Policy(u + 1);
    ASSERT_TRUE(learner->AddChunk(a.Chunk(policy, 256)).ok());
    ASSERT_TRUE(learner->AddChunk(b.Chunk(policy, 256)).ok());
    UpdateLog log;
    ASSERT_TRUE(learner->Update(&oracle, &log).ok());
    for (const auto& e : log.episodes) {
      if (u < 10) first += e.oracle_return, ++n_first;
      if (u >= 90) last += e.oracle_return, ++n_last;
    }
  }
  ASSERT_GT(n_first, 0);
  ASSERT_GT(n_last, 0);
  EXPECT_GT(last / n_last, first / n_first + 2.0)
      << "first " << first / n_first << ", last " << last / n_last;
}

}  // namespace
}  // namespace clrvis
