// RolloutWorker: sends exactly the steps it was asked for in chunks of at most max_chunk_steps
// rows, each saying where in its episode it starts; newer weights drop rows of older ones not
// yet sent; the same seed gives the same chunks.
#include "actors/rollout_worker.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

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

std::unique_ptr<RolloutWorker> Worker(int envs, uint64_t seed = 3) {
  RolloutWorkerOptions o;
  o.env = "reacher";
  o.actor_id = "actor-7";
  o.envs = envs;
  o.seed = seed;
  o.max_chunk_steps = 64;
  return std::move(RolloutWorker::Create(o)).value();
}

TEST(RolloutWorkerTest, SendsExactlyItsStepsInChunks) {
  auto worker = Worker(2);
  SnapshotPolicy policy(SmallPolicy(5));
  std::vector<RolloutChunk> sent;
  const auto sink = [&](const RolloutChunk& c) {
    sent.push_back(c);
    return Status::Ok();
  };
  worker->SetRollout(5, 100);
  ASSERT_TRUE(worker->has_work());
  EXPECT_EQ(*worker->Step(&policy, 1000, sink), 200);
  EXPECT_FALSE(worker->has_work());
  EXPECT_EQ(*worker->Step(&policy, 1000, sink), 0);  // holds still until given more
  ASSERT_EQ(sent.size(), 4u);                        // per env: 64 rows, then the 36 left
  const int rows[4] = {64, 36, 64, 36};
  const uint32_t starts[4] = {0, 14, 0, 14};  // 50-step episodes go on across chunks
  for (size_t k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(sent[k].steps, rows[k]);
    EXPECT_EQ(sent[k].env_index, k < 2 ? 0u : 1u);
    EXPECT_EQ(sent[k].episode_step, starts[k]);
    EXPECT_EQ(sent[k].policy_version, 5u);
    EXPECT_EQ(sent[k].sequence_number, k);
    EXPECT_EQ(sent[k].actor_id, "actor-7");
    EXPECT_TRUE(sent[k].Validate(11, 2).ok());
  }
  // within a chunk each row starts where the last one ended, except after an episode's end
  const RolloutChunk& c = sent[0];
  for (int t = 0; t + 1 < c.steps; ++t) {
    if (c.truncated[t]) continue;
    for (int i = 0; i < 11; ++i) ASSERT_EQ(c.next_obs[t * 11 + i], c.obs[(t + 1) * 11 + i]);
  }
  EXPECT_EQ(c.truncated[49], 1);
  EXPECT_EQ(worker->steps(), 200u);
  EXPECT_EQ(worker->chunks(), 4u);
}

TEST(RolloutWorkerTest, NewerWeightsDropRowsOfOlderOnes) {
  auto worker = Worker(1);
  SnapshotPolicy policy(SmallPolicy(1));
  std::vector<RolloutChunk> sent;
  const auto sink = [&](const RolloutChunk& c) {
    sent.push_back(c);
    return Status::Ok();
  };
  worker->SetRollout(1, 100);
  EXPECT_EQ(*worker->Step(&policy, 30, sink), 30);
  EXPECT_TRUE(sent.empty());  // 30 rows wait for the chunk to fill
  worker->SetRollout(2, 10);
  EXPECT_EQ(*worker->Step(&policy, 1000, sink), 10);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].steps, 10);
  EXPECT_EQ(sent[0].policy_version, 2u);
  EXPECT_EQ(sent[0].episode_step, 30u);  // the episode went on
}

TEST(RolloutWorkerTest, TheSameSeedGivesTheSameChunks) {
  std::vector<RolloutChunk> a, b;
  for (auto* out : {&a, &b}) {
    auto worker = Worker(2, 11);
    SnapshotPolicy policy(SmallPolicy(1));
    worker->SetRollout(1, 80);
    ASSERT_TRUE(worker
                    ->Step(&policy, 1000,
                           [out](const RolloutChunk& c) {
                             out->push_back(c);
                             return Status::Ok();
                           })
                    .ok());
  }
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].obs, b[k].obs);
    EXPECT_EQ(a[k].actions, b[k].actions);
    EXPECT_EQ(a[k].log_probs, b[k].log_probs);
  }
  EXPECT_FALSE(RolloutWorker::Create(RolloutWorkerOptions{"reacher", "", "a", 0, 0, 64}).ok());
}

}  // namespace
}  // namespace clrvis
