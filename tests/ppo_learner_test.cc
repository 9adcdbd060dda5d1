// PpoLearner, the learner half of distributed PPO, fed the chunks of an actor's RolloutWorker
// stepping the learner's current weights: it takes exactly one rollout,
// refuses malformed chunks without change, never trains on the chunks' oracle rewards,
// resumes bit for bit from a checkpoint, and learns Reacher.
#include "learner/ppo_learner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "actors/rollout_worker.h"

namespace clrvis {
namespace {

// An actor's rollout worker (actors/rollout_worker.h), one env, stepped with the learner's
// published policy: the chunks PpoLearner gets are the ones real actors send.
class WorkerActor {
 public:
  explicit WorkerActor(uint64_t seed, const std::string& id = "worker") {
    RolloutWorkerOptions o;
    o.env = "reacher";
    o.actor_id = id;
    o.seed = seed;
    o.max_chunk_steps = 1 << 20;
    worker_ = std::move(RolloutWorker::Create(o)).value();
  }
  RolloutChunk Chunk(const PolicySnapshot& policy, int steps) {
    SnapshotPolicy pi(policy);
    worker_->SetRollout(policy.version, steps);
    RolloutChunk chunk;
    auto taken = worker_->Step(&pi, steps, [&](const RolloutChunk& c) {
      chunk = c;
      return Status::Ok();
    });
    EXPECT_TRUE(taken.ok() && *taken == steps);
    return chunk;
  }

 private:
  std::unique_ptr<RolloutWorker> worker_;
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
  WorkerActor actor(1);
  RolloutChunk c = actor.Chunk(learner->Policy(1), 300);
  RolloutChunk bad = c;
  bad.log_probs.pop_back();
  EXPECT_FALSE(learner->AddChunk(bad).ok());
  bad = c;
  bad.obs[5] = NAN;
  EXPECT_FALSE(learner->AddChunk(bad).ok());
  bad = c;
  bad.obs_dim = 17;
  EXPECT_FALSE(learner->AddChunk(bad).ok());
  EXPECT_EQ(learner->needed(), 512);  // nothing of them was taken
  EXPECT_EQ(*learner->AddChunk(c), 300);
  EXPECT_EQ(*learner->AddChunk(actor.Chunk(learner->Policy(1), 300)), 212);  // trimmed
  EXPECT_TRUE(learner->ready());
  EXPECT_EQ(*learner->AddChunk(c), 0);
  OracleRewardSource oracle(*FindTask("reacher"));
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
  WorkerActor actor_a(3), actor_b(3);
  OracleRewardSource oracle(*FindTask("reacher"));
  std::mt19937 scramble(9);
  for (int u = 0; u < 3; ++u) {
    RolloutChunk ca = actor_a.Chunk(a->Policy(u + 1), 512);
    RolloutChunk cb = actor_b.Chunk(b->Policy(u + 1), 512);
    for (float& r : cb.oracle_rewards) r = static_cast<float>(scramble() % 1000) - 500.f;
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
  WorkerActor actor(5);
  OracleRewardSource oracle(*FindTask("reacher"));
  UpdateLog log;
  for (int u = 0; u < 2; ++u) {
    ASSERT_TRUE(original->AddChunk(actor.Chunk(original->Policy(u + 1), 512)).ok());
    ASSERT_TRUE(original->Update(&oracle, &log).ok());
  }
  ASSERT_TRUE(original->Save(path).ok());
  auto resumed = std::move(PpoLearner::Create(Options())).value();
  ASSERT_TRUE(resumed->Load(path).ok());
  EXPECT_EQ(resumed->update(), 2);
  const RolloutChunk next = actor.Chunk(original->Policy(3), 512);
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
  WorkerActor a(7, "a"), b(8, "b");
  OracleRewardSource oracle(*FindTask("reacher"));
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
