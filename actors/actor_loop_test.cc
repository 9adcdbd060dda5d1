// ActorLoop without DDS, on a manual clock: weights refused when older or malformed (counted);
// its rollout slots stepped only once a learner reads its chunks; a request's states sampled
// only with the request's policy and its frame readers (a recorder too when it asks for more),
// saying why after 10 s of waiting, its own slots only with their ids, once, and a lost actor's
// slot handed on after its own; the learner's word (suspect, stopping); the fault
// never-deliver sends nothing.
#include "actors/actor_loop.h"

#include <gtest/gtest.h>

#include <vector>

#include "actors/small_policy_test_util.h"

namespace clrvis {
namespace {

PolicySnapshot SmallPolicy(const std::string& env = "reacher") {
  return SmallReacherPolicy(0, env);
}

// frame_readers 3 (the run's roles), policy 4, 20 states of 2 slots, both actor-0's
SampleRequest Request(uint32_t frame_readers = 3) {
  SampleRequest r;
  r.round = 0;
  r.request = 1;
  r.states_wanted = 20;
  r.slots = 2;
  r.policy_version = 4;
  r.seed = 21;
  r.states_per_episode = 10;
  r.work = {{0, "actor-0"}, {1, "actor-0"}};
  r.frame_readers = frame_readers;
  return r;
}

// what the loop sent, and whom its writers reach (everyone, unless a test says otherwise)
struct Sent : ActorOutputs {
  Status SendChunk(const RolloutChunk& c) override {
    chunks.push_back(c);
    return Status::Ok();
  }
  Status SendFrame(const LabelFrame& f) override {
    frames.push_back(f);
    return Status::Ok();
  }
  bool LearnerReads() const override { return learner; }
  FrameReach Frames() const override { return reach; }
  std::string FrameReaderRoles() const override { return "learner, embedder, labeler, recorder"; }
  std::vector<RolloutChunk> chunks;
  std::vector<LabelFrame> frames;
  bool learner = true;
  FrameReach reach{3, 3, 1, 4};
};

class ActorLoopTest : public ::testing::Test {
 protected:
  void SetUp() override { loop_ = Make(ActorLoopOptions::Fault::kNone); }
  std::unique_ptr<ActorLoop> Make(ActorLoopOptions::Fault fault) {
    ActorLoopOptions o;
    o.fault = fault;
    return std::move(ActorLoop::Create(o, &clock_)).value();
  }
  // Work until there is none; how many slices worked
  int WorkAll(ActorLoop* loop) {
    int slices = 0;
    while (*loop->Work(&sent_)) ++slices;
    return slices;
  }

  ManualClock clock_;
  std::unique_ptr<ActorLoop> loop_;
  Sent sent_;
};

TEST_F(ActorLoopTest, RefusesOlderAndMalformedWeights) {
  loop_->OnWeights(4, SmallPolicy(), {});
  EXPECT_EQ(loop_->policy_version(), 4u);
  loop_->OnWeights(4, SmallPolicy(), {});  // not newer
  loop_->OnWeights(3, SmallPolicy(), {});
  EXPECT_EQ(loop_->counters().stale_weights, 2u);
  loop_->OnWeights(5, SmallPolicy("swimmer"), {});  // another environment's
  loop_->OnWeights(6, InvalidArgument("not a policy"), {});
  loop_->OnWeights(7, SmallPolicy(), {9, {{0, "actor-0", 1u << 25, FreshSlot(0)}}});  // too long
  EXPECT_EQ(loop_->counters().malformed_weights, 3u);
  EXPECT_EQ(loop_->policy_version(), 4u);
  EXPECT_EQ(*loop_->Report().Counter("policy_version"), 4u);
}

TEST_F(ActorLoopTest, StepsItsSlotsOnceALearnerReadsItsChunks) {
  loop_->OnWeights(4, SmallPolicy(), {9, {{0, "actor-0", 100, FreshSlot(0)}}});
  sent_.learner = false;
  EXPECT_FALSE(*loop_->Work(&sent_));
  EXPECT_TRUE(sent_.chunks.empty());
  sent_.learner = true;
  EXPECT_GT(WorkAll(loop_.get()), 0);
  ASSERT_FALSE(sent_.chunks.empty());
  EXPECT_EQ(sent_.chunks.front().policy_version, 4u);
  EXPECT_EQ(*loop_->Report().Counter("steps"), 100u);
}

TEST_F(ActorLoopTest, SamplesWithTheRequestsPolicyOnceItsFrameReadersAreThere) {
  loop_->OnRequest(Request());
  loop_->OnWeights(3, SmallPolicy(), {});
  EXPECT_FALSE(*loop_->Work(&sent_));  // policy 3, the request's is 4
  loop_->OnWeights(4, SmallPolicy(), {});
  sent_.reach.frame_roles = 2;
  EXPECT_FALSE(*loop_->Work(&sent_));  // a role would miss the frames
  ::testing::internal::CaptureStderr();
  clock_.Advance(11);
  EXPECT_FALSE(*loop_->Work(&sent_));
  const std::string said = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(said.find("round 0's states wait for policy 4 (have 4) and readers of 3 of the run's "
                      "frame-reading roles (2 matched"),
            std::string::npos)
      << said;
  EXPECT_TRUE(sent_.frames.empty());
  sent_.reach.frame_roles = 3;
  WorkAll(loop_.get());
  EXPECT_EQ(sent_.frames.size(), 20u);
  EXPECT_EQ(*loop_->Report().Counter("frames"), 20u);
  for (const LabelFrame& f : sent_.frames) EXPECT_EQ(f.actor_id, "actor-0");
}

TEST_F(ActorLoopTest, ARequestForMoreFrameReadersThanTheRunsRolesWaitsForARecorder) {
  loop_->OnWeights(4, SmallPolicy(), {});
  loop_->OnRequest(Request(4));
  sent_.reach.recorder = 0;
  EXPECT_FALSE(*loop_->Work(&sent_));
  sent_.reach.recorder = 1;
  EXPECT_TRUE(*loop_->Work(&sent_));
  EXPECT_FALSE(sent_.frames.empty());
}

TEST_F(ActorLoopTest, SaysWhatTheLearnerSaysOfIt) {
  NodeReport learner;
  learner.role = "learner";
  learner.health = Health::kDegraded;
  learner.Add(std::string(kSuspectCounterPrefix) + "actor-0", 1);
  loop_->OnLearnerStatus(learner);
  NodeReport r = loop_->Report();
  EXPECT_EQ(r.health, Health::kDegraded);
  EXPECT_NE(r.detail.find("suspect"), std::string::npos) << r.detail;
  EXPECT_EQ(*r.Counter("suspected"), 1u);
  loop_->OnLearnerStatus(NodeReport{});  // no longer named
  EXPECT_EQ(loop_->Report().health, Health::kOk);
  EXPECT_FALSE(loop_->learner_finished());
  NodeReport stopping;
  stopping.health = Health::kStopping;
  loop_->OnLearnerStatus(stopping);
  EXPECT_TRUE(loop_->learner_finished());
  EXPECT_EQ(*loop_->Report().Counter("learner_finished"), 1u);
}

TEST_F(ActorLoopTest, TheFaultNeverDeliverTakesItsSlotsAndSendsNothing) {
  auto stuck = Make(ActorLoopOptions::Fault::kNeverDeliver);
  stuck->OnWeights(4, SmallPolicy(), {9, {{0, "actor-0", 100, FreshSlot(0)}}});
  stuck->OnRequest(Request());
  EXPECT_EQ(WorkAll(stuck.get()), 0);
  EXPECT_TRUE(sent_.chunks.empty());
  EXPECT_TRUE(sent_.frames.empty());
  EXPECT_NE(stuck->Report().detail.find("never-deliver"), std::string::npos);
}

// Only its own sample slots, with the ids of their places in the round; the same request again,
// or an older one of the round, is ignored.
TEST_F(ActorLoopTest, SamplesItsOwnSlotsWithTheirIdsOnce) {
  loop_->OnWeights(4, SmallPolicy(), {});
  SampleRequest r = Request();
  r.round = 2;
  r.states_wanted = 25;
  r.work = {{0, "actor-9"}, {1, "actor-0"}};  // slot 1's 12 of the 25
  loop_->OnRequest(r);
  WorkAll(loop_.get());
  std::vector<uint64_t> ids, want;
  for (const LabelFrame& f : sent_.frames) {
    EXPECT_EQ(f.round, 2u);
    EXPECT_EQ(f.actor_id, "actor-0");
    EXPECT_EQ(f.state.size(), 11u);
    ids.push_back(f.state_id);
  }
  for (uint32_t k = 0; k < 12; ++k) want.push_back(StateId(2, 1, k));
  EXPECT_EQ(ids, want);
  loop_->OnRequest(r);  // again
  EXPECT_EQ(WorkAll(loop_.get()), 0);
  EXPECT_EQ(sent_.frames.size(), 12u);
}

// The learner lost an actor mid-round and hands its sample slot to this one with another
// request of the round: this actor samples it after its own, with the slot's ids; the round's
// older request, arriving late, changes nothing.
TEST_F(ActorLoopTest, TakesALostActorsSlotAfterItsOwn) {
  loop_->OnWeights(4, SmallPolicy(), {});
  SampleRequest first = Request();
  first.round = 2;
  first.work = {{0, "actor-0"}, {1, "actor-9"}};
  SampleRequest handed = first;
  handed.request = first.request + 1;
  handed.work = {{1, "actor-0"}};
  loop_->OnRequest(first);
  loop_->OnRequest(handed);
  WorkAll(loop_.get());
  std::vector<uint64_t> ids, want;
  for (const LabelFrame& f : sent_.frames) ids.push_back(f.state_id);
  for (uint32_t k = 0; k < 10; ++k) want.push_back(StateId(2, 0, k));
  for (uint32_t k = 0; k < 10; ++k) want.push_back(StateId(2, 1, k));
  EXPECT_EQ(ids, want);  // its own slot's, then the one handed on
  loop_->OnRequest(first);
  EXPECT_EQ(WorkAll(loop_.get()), 0);
  EXPECT_EQ(sent_.frames.size(), 20u);
}

}  // namespace
}  // namespace clrvis
