// PpoLearner, the learner half of distributed PPO, fed the chunks of actors' RolloutWorkers
// stepping the learner's current weights on its rollout slots: it takes exactly one rollout,
// refuses malformed chunks without change, places rows by slot whatever order they come in,
// never trains on the chunks' oracle rewards, resumes bit for bit from a checkpoint, and
// learns Reacher.
#include "learner/ppo_learner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "actors/rollout_worker.h"

namespace clrvis {
namespace {

// An actor's rollout worker (actors/rollout_worker.h) stepping what the learner is missing with
// its published policy, as the learner's rollout order says: the chunks PpoLearner gets are the
// ones real actors send.
class WorkerActor {
 public:
  explicit WorkerActor(const std::string& id = "worker") : id_(id) {
    RolloutWorkerOptions o;
    o.env = "reacher";
    o.actor_id = id;
    o.max_chunk_steps = 1 << 20;
    worker_ = std::move(RolloutWorker::Create(o)).value();
  }
  // `steps` (all that is missing if negative) of `slot` from where the learner has it.
  RolloutChunk Chunk(const PpoLearner& learner, const PolicySnapshot& policy, uint32_t slot,
                     int steps = -1) {
    return Chunk(policy, slot, learner.slot_state(static_cast<int>(slot)),
                 steps >= 0 ? steps : Missing(learner, slot));
  }
  // `steps` of `slot` from `from`
  RolloutChunk Chunk(const PolicySnapshot& policy, uint32_t slot, const SlotState& from,
                     int steps) {
    SnapshotPolicy pi(policy);
    EXPECT_TRUE(
        worker_->SetWork(policy.version, kSeed, {{slot, id_, static_cast<uint32_t>(steps), from}})
            .ok());
    RolloutChunk chunk;
    auto taken = worker_->Step(&pi, steps, [&](const RolloutChunk& c) {
      chunk = c;
      return Status::Ok();
    });
    EXPECT_TRUE(taken.ok() && *taken == steps);
    return chunk;
  }
  static int Missing(const PpoLearner& learner, uint32_t slot) {
    for (const PpoLearner::Missing& m : learner.MissingSteps()) {
      if (m.slot == slot) return m.steps;
    }
    return 0;
  }
  static constexpr uint64_t kSeed = 17;

 private:
  std::string id_;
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
  WorkerActor actor;
  const PolicySnapshot policy = learner->Policy(1);
  const RolloutChunk c = actor.Chunk(*learner, policy, 0, 300);
  RolloutChunk bad = c;
  bad.log_probs.pop_back();
  EXPECT_FALSE(learner->AddChunk(bad).ok());
  bad = c;
  bad.obs[5] = NAN;
  EXPECT_FALSE(learner->AddChunk(bad).ok());
  bad = c;
  bad.obs_dim = 17;
  EXPECT_FALSE(learner->AddChunk(bad).ok());
  bad = c;
  bad.slot = 1;  // the run has one slot
  bad.end.slot = 1;
  EXPECT_FALSE(learner->AddChunk(bad).ok());
  EXPECT_EQ(learner->needed(), 512);  // nothing of them was taken
  EXPECT_EQ(*learner->AddChunk(c), 300);
  EXPECT_EQ(learner->slot_state(0), c.end);
  // past the slot's part of the rollout: refused whole
  EXPECT_FALSE(learner->AddChunk(actor.Chunk(policy, 0, c.end, 300)).ok());
  EXPECT_EQ(learner->needed(), 212);
  EXPECT_EQ(*learner->AddChunk(actor.Chunk(*learner, policy, 0)), 212);
  EXPECT_TRUE(learner->ready());
  EXPECT_EQ(*learner->AddChunk(c), 0);  // rows it has
  OracleRewardSource oracle(*FindTask("reacher"));
  UpdateLog log;
  ASSERT_TRUE(learner->Update(&oracle, &log).ok());
  EXPECT_EQ(log.global_step, 512);
  EXPECT_EQ(learner->needed(), 512);
  EXPECT_EQ(learner->slot_state(0).steps, 512u);
  // ten whole 50-step episodes fit in 512 steps; the second chunk's first episode continues
  // the first chunk's, so its episodes are whole too
  EXPECT_EQ(log.episodes.size(), 10u);
  for (const auto& e : log.episodes) EXPECT_EQ(e.length, 50);
}

// Two slots' chunks placed by slot: the update is the same whichever comes first, and whether
// a slot's steps come in one chunk or in two.
TEST(PpoLearnerTest, RowsArePlacedBySlotWhateverOrderTheyCome) {
  PpoLearnerOptions o = Options();
  o.slots = 2;
  auto a = std::move(PpoLearner::Create(o)).value();
  auto b = std::move(PpoLearner::Create(o)).value();
  WorkerActor x("x"), y("y");
  const PolicySnapshot policy = a->Policy(1);
  const RolloutChunk slot0 = x.Chunk(*a, policy, 0), slot1 = y.Chunk(*a, policy, 1);
  ASSERT_EQ(slot0.steps, 256);
  ASSERT_TRUE(a->AddChunk(slot0).ok());
  ASSERT_TRUE(a->AddChunk(slot1).ok());
  const RolloutChunk head = y.Chunk(*b, policy, 1, 100);
  ASSERT_TRUE(b->AddChunk(head).ok());
  ASSERT_TRUE(b->AddChunk(x.Chunk(*b, policy, 1)).ok());  // the rest of slot 1, by another actor
  ASSERT_TRUE(b->AddChunk(slot0).ok());
  OracleRewardSource oracle(*FindTask("reacher"));
  UpdateLog la, lb;
  ASSERT_TRUE(a->Update(&oracle, &la).ok());
  ASSERT_TRUE(b->Update(&oracle, &lb).ok());
  ASSERT_EQ(a->params().size(), b->params().size());
  for (Eigen::Index i = 0; i < a->params().size(); ++i) ASSERT_EQ(a->params()(i), b->params()(i));
  EXPECT_EQ(a->slot_state(1), b->slot_state(1));
  EXPECT_EQ(la.episodes.size(), lb.episodes.size());
}

// The chunks' oracle rewards are for the log: scrambling them changes no trained weight.
TEST(PpoLearnerTest, NeverTrainsOnTheChunksOracleRewards) {
  auto a = std::move(PpoLearner::Create(Options())).value();
  auto b = std::move(PpoLearner::Create(Options())).value();
  WorkerActor actor_a, actor_b;
  OracleRewardSource oracle(*FindTask("reacher"));
  std::mt19937 scramble(9);
  for (int u = 0; u < 3; ++u) {
    RolloutChunk ca = actor_a.Chunk(*a, a->Policy(u + 1), 0);
    RolloutChunk cb = actor_b.Chunk(*b, b->Policy(u + 1), 0);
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
  WorkerActor actor;
  OracleRewardSource oracle(*FindTask("reacher"));
  UpdateLog log;
  for (int u = 0; u < 2; ++u) {
    ASSERT_TRUE(original->AddChunk(actor.Chunk(*original, original->Policy(u + 1), 0)).ok());
    ASSERT_TRUE(original->Update(&oracle, &log).ok());
  }
  // saved with part of the next rollout in: the resumed learner gathers that rollout again
  ASSERT_TRUE(original->AddChunk(actor.Chunk(*original, original->Policy(3), 0, 100)).ok());
  ASSERT_TRUE(original->Save(path).ok());
  auto resumed = std::move(PpoLearner::Create(Options())).value();
  ASSERT_TRUE(resumed->Load(path).ok());
  EXPECT_EQ(resumed->update(), 2);
  EXPECT_EQ(resumed->needed(), 512);
  EXPECT_EQ(resumed->slot_state(0).steps, 1024u);
  auto fresh = std::move(PpoLearner::Create(Options())).value();  // the original, had it stopped
  ASSERT_TRUE(fresh->Load(path).ok());
  const RolloutChunk next = actor.Chunk(*resumed, original->Policy(3), 0);
  for (auto* l : {fresh.get(), resumed.get()}) {
    ASSERT_TRUE(l->AddChunk(next).ok());
    ASSERT_TRUE(l->Update(&oracle, &log).ok());
  }
  ASSERT_TRUE(original->AddChunk(actor.Chunk(*original, original->Policy(3), 0)).ok());
  ASSERT_TRUE(original->Update(&oracle, &log).ok());
  for (Eigen::Index i = 0; i < original->params().size(); ++i) {
    ASSERT_EQ(original->params()(i), resumed->params()(i));
  }
  EXPECT_EQ(original->slot_state(0), resumed->slot_state(0));
  // a file of another shape changes nothing
  PpoLearnerOptions other = Options();
  other.ppo.hidden = {8};
  auto small = std::move(PpoLearner::Create(other)).value();
  const nn::VecX<float> before = small->params();
  EXPECT_FALSE(small->Load(path).ok());
  EXPECT_EQ(small->params(), before);
  other = Options();
  other.slots = 2;  // another layout
  EXPECT_NE(std::move(PpoLearner::Create(other)).value()->Load(path).message().find("slots"),
            std::string::npos);
}

TEST(PpoLearnerTest, LearnsReacherFromChunks) {
  PpoLearnerOptions o = Options(100 * 512);
  o.ppo.gamma = 0.9;
  o.ppo.n_epochs = 5;
  o.ppo.batch_size = 32;
  o.ppo.learning_rate = 1e-3;
  o.slots = 2;
  auto learner = std::move(PpoLearner::Create(o)).value();
  WorkerActor a("a"), b("b");
  OracleRewardSource oracle(*FindTask("reacher"));
  double first = 0, last = 0;
  int n_first = 0, n_last = 0;
  for (int u = 0; u < 100; ++u) {
    const PolicySnapshot policy = learner->Policy(u + 1);
    const RolloutChunk ca = a.Chunk(*learner, policy, 0), cb = b.Chunk(*learner, policy, 1);
    ASSERT_TRUE(learner->AddChunk(ca).ok());
    ASSERT_TRUE(learner->AddChunk(cb).ok());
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
