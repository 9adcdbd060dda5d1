// RolloutWorker: steps exactly the rollout slots the learner gave it, in chunks of at most
// max_chunk_steps rows that say where in the slot they start and end; a slot continued from a
// chunk's end state, by any worker, gives the rows one worker stepping on would have given;
// newer work drops rows of older work not yet sent; a start state that does not fit the
// environment is refused.
#include "actors/rollout_worker.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

constexpr uint64_t kSeed = 11;

// a small Reacher policy with fixed, non-zero weights
PolicySnapshot SmallPolicy(uint64_t version) {
  PolicySnapshot s;
  s.version = version;
  s.env = "reacher";
  s.obs_dim = 11;
  s.act_dim = 2;
  s.hidden = {8};
  s.normalize_obs = false;
  const int n = s.ActorSpec().NumParams() + s.act_dim;
  for (int i = 0; i < n; ++i) s.params.push_back(0.05f * static_cast<float>((i * 7) % 11 - 5));
  return s;
}

std::unique_ptr<RolloutWorker> Worker(const std::string& id = "actor-7") {
  RolloutWorkerOptions o;
  o.env = "reacher";
  o.actor_id = id;
  o.max_chunk_steps = 64;
  return std::move(RolloutWorker::Create(o)).value();
}

// Steps everything the worker was given with `version`'s policy; the chunks it sent.
std::vector<RolloutChunk> StepAll(RolloutWorker* worker, uint64_t version) {
  SnapshotPolicy policy(SmallPolicy(version));
  std::vector<RolloutChunk> sent;
  EXPECT_TRUE(worker
                  ->Step(&policy, 100000,
                         [&](const RolloutChunk& c) {
                           sent.push_back(c);
                           return Status::Ok();
                         })
                  .ok());
  return sent;
}

TEST(RolloutWorkerTest, StepsExactlyItsSlotsInChunks) {
  auto worker = Worker();
  ASSERT_TRUE(worker
                  ->SetWork(5, kSeed,
                            {{0, "actor-7", 100, FreshSlot(0)},
                             {1, "actor-8", 100, FreshSlot(1)},  // another actor's
                             {2, "actor-7", 100, FreshSlot(2)}})
                  .ok());
  ASSERT_TRUE(worker->has_work());
  EXPECT_EQ(worker->slots(), 2);
  const std::vector<RolloutChunk> sent = StepAll(worker.get(), 5);
  EXPECT_FALSE(worker->has_work());
  SnapshotPolicy policy(SmallPolicy(5));
  EXPECT_EQ(*worker->Step(&policy, 1000, [](const RolloutChunk&) { return Status::Ok(); }), 0);
  ASSERT_EQ(sent.size(), 4u);  // per slot: 64 rows, then the 36 left
  const int rows[4] = {64, 36, 64, 36};
  const uint32_t slots[4] = {0, 0, 2, 2};
  const uint64_t first[4] = {0, 64, 0, 64};
  const uint32_t starts[4] = {0, 14, 0, 14};  // 50-step episodes go on across chunks
  for (size_t k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(sent[k].steps, rows[k]);
    EXPECT_EQ(sent[k].slot, slots[k]);
    EXPECT_EQ(sent[k].first_step, first[k]);
    EXPECT_EQ(sent[k].episode_step, starts[k]);
    EXPECT_EQ(sent[k].policy_version, 5u);
    EXPECT_EQ(sent[k].sequence_number, k);
    EXPECT_EQ(sent[k].actor_id, "actor-7");
    EXPECT_EQ(sent[k].end.steps, first[k] + rows[k]);
    EXPECT_TRUE(sent[k].Validate(11, 2).ok());
  }
  // 100 steps: two whole episodes, the third not begun
  EXPECT_EQ(sent[1].end.episode, 2u);
  EXPECT_EQ(sent[1].end.episode_step, 0u);
  // within a chunk each row starts where the last one ended, except after an episode's end
  const RolloutChunk& c = sent[0];
  for (int t = 0; t + 1 < c.steps; ++t) {
    if (c.truncated[t]) continue;
    for (int i = 0; i < 11; ++i) ASSERT_EQ(c.next_obs[t * 11 + i], c.obs[(t + 1) * 11 + i]);
  }
  EXPECT_EQ(c.truncated[49], 1);
  EXPECT_EQ(worker->steps(), 200u);
  EXPECT_EQ(worker->chunks(), 4u);
  // two slots of one seed are different streams
  EXPECT_NE(sent[0].actions, sent[2].actions);
}

// The property the run's repeatability rests on: a slot stepped 130 steps by one worker, or
// 37 steps by one and the rest by another from the state the first one's chunk ended in, gives
// the same rows, float for float.
TEST(RolloutWorkerTest, ASlotContinuedFromItsEndStateGivesTheSameRows) {
  auto whole = Worker("a");
  ASSERT_TRUE(whole->SetWork(1, kSeed, {{3, "a", 130, FreshSlot(3)}}).ok());
  const std::vector<RolloutChunk> one = StepAll(whole.get(), 1);
  auto first = Worker("b");
  ASSERT_TRUE(first->SetWork(1, kSeed, {{3, "b", 37, FreshSlot(3)}}).ok());
  const std::vector<RolloutChunk> head = StepAll(first.get(), 1);
  ASSERT_EQ(head.size(), 1u);
  auto second = Worker("c");
  ASSERT_TRUE(second->SetWork(2, kSeed, {{3, "c", 93, head[0].end}}).ok());
  std::vector<RolloutChunk> two = head;
  for (const RolloutChunk& c : StepAll(second.get(), 2)) two.push_back(c);
  // the rows of both, in order
  auto rows = [](const std::vector<RolloutChunk>& chunks) {
    std::vector<float> obs, next, actions, logp, reward;
    for (const RolloutChunk& c : chunks) {
      obs.insert(obs.end(), c.obs.begin(), c.obs.end());
      next.insert(next.end(), c.next_obs.begin(), c.next_obs.end());
      actions.insert(actions.end(), c.actions.begin(), c.actions.end());
      logp.insert(logp.end(), c.log_probs.begin(), c.log_probs.end());
      reward.insert(reward.end(), c.oracle_rewards.begin(), c.oracle_rewards.end());
    }
    return std::vector<std::vector<float>>{obs, next, actions, logp, reward};
  };
  EXPECT_EQ(rows(one), rows(two));
  EXPECT_EQ(one.back().end, two.back().end);
  EXPECT_EQ(two[1].first_step, 37u);
}

TEST(RolloutWorkerTest, NewerWorkDropsRowsOfOlderWork) {
  auto worker = Worker();
  SnapshotPolicy policy(SmallPolicy(1));
  std::vector<RolloutChunk> sent;
  const auto sink = [&](const RolloutChunk& c) {
    sent.push_back(c);
    return Status::Ok();
  };
  ASSERT_TRUE(worker->SetWork(1, kSeed, {{0, "actor-7", 100, FreshSlot(0)}}).ok());
  EXPECT_EQ(*worker->Step(&policy, 30, sink), 30);
  EXPECT_TRUE(sent.empty());  // 30 rows wait for the chunk to fill
  ASSERT_TRUE(worker->SetWork(2, kSeed, {{0, "actor-7", 10, FreshSlot(0)}}).ok());
  EXPECT_EQ(*worker->Step(&policy, 1000, sink), 10);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].steps, 10);
  EXPECT_EQ(sent[0].policy_version, 2u);
  EXPECT_EQ(sent[0].first_step, 0u);  // from the state the newer work gave, not where it was
}

TEST(RolloutWorkerTest, AStartStateThatDoesNotFitIsRefused) {
  auto worker = Worker();
  SlotState bad = FreshSlot(0);
  bad.started = true;
  bad.physics = {1.0, 2.0};  // Reacher's state has more
  EXPECT_FALSE(worker->SetWork(1, kSeed, {{0, "actor-7", 10, bad}}).ok());
  EXPECT_FALSE(worker->has_work());
  RolloutWorkerOptions o;
  o.max_chunk_steps = 0;
  EXPECT_FALSE(RolloutWorker::Create(o).ok());
}

}  // namespace
}  // namespace clrvis
