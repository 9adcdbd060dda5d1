// The actor node as a real process over real DDS, driven by this test as its learner (what it
// decides is actors/actor_loop.h's, unit-tested there on a manual clock): it steps exactly the
// rollout slots its weights give it, from the states they give, as chunks of one slot's
// consecutive steps; it refuses older and malformed weights (and counts them in its
// NodeStatus); its frames wait for the run's frame-reading roles, matched over DDS, and not for
// a recorder.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "actors/env_spec.h"
#include "core/dds/endpoint.h"
#include "core/dds/node_status_msg.h"
#include "core/dds/rollout_msg.h"
#include "core/dds/sampling_msg.h"
#include "core/dds/weights_msg.h"
#include "core/image.h"
#include "core/nn/policy_snapshot.h"
#include "learner/ppo_learner.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

class ActorNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const int domain = testing::UniqueDomainId() + 16;
    config_ = ::testing::TempDir() + "/actor_" + std::to_string(getpid()) + ".yaml";
    // the test plays the learner alone: the actor never meets an embedder or labeler, and must
    // not make itself again for it (ActorDiscoveryTest has a lone actor that does)
    std::ofstream(config_) << "env: {name: reacher}\nrender: {width: 64, height: 64}\n"
                           << "dds: {discovery_deadline_s: 0}\n";
    dds::ParticipantOptions o;
    o.domain_id = domain;
    o.partition = testing::UniquePartition();
    o.name = "learner";  // the actor sends frames to the run's learner, embedder and labeler
    participant_ = std::move(dds::Participant::Create(o)).value();
    weights_ = std::move(dds::Writer<msg::PolicyWeights>::Create(participant_.get())).value();
    requests_ = std::move(dds::Writer<msg::SampleRequest>::Create(participant_.get())).value();
    chunks_ = std::move(dds::Reader<msg::RolloutChunk>::Create(participant_.get())).value();
    frames_ = std::move(dds::Reader<msg::LabelFrame>::Create(participant_.get())).value();
    status_ = std::move(dds::Reader<msg::NodeStatus>::Create(participant_.get())).value();
    auto started = testing::StartProcess(
        {testing::BuiltProgram("deploy/clrvis"), "actor", "--config", config_, "--domain",
         std::to_string(domain), "--partition", testing::UniquePartition(), "--id", "actor-0"});
    ASSERT_TRUE(started.has_value());
    node_.emplace(std::move(*started));
    ASSERT_TRUE(weights_->WaitForReaders(1, 30s).ok());
    ASSERT_TRUE(requests_->WaitForReaders(1, 30s).ok());
    PpoLearnerOptions lo;
    lo.env = "reacher";
    lo.ppo.hidden = {16, 16};
    policy_ = std::move(PpoLearner::Create(lo)).value()->Policy(0);
  }
  void TearDown() override {
    if (node_) {
      node_->Signal(SIGINT);
      EXPECT_EQ(node_->Wait(20s), std::optional<int>(0));
    }
  }
  void SendWeights(uint64_t version, std::vector<SlotWork> work = {}) {
    policy_.version = version;
    ASSERT_TRUE(weights_->Write(ToMessage(policy_, RolloutOrder{5, std::move(work)})).ok());
  }
  // the newest value of an actor status counter, waiting for a status with it at >= want
  uint64_t WaitForCounter(const std::string& name, uint64_t want) {
    uint64_t value = 0;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < deadline) {
      msg::NodeStatus s;
      if (!status_->TakeWithin(500ms, &s).ok()) continue;
      value = FromMessage(s).Counter(name).value_or(value);
      if (value >= want) break;
    }
    return value;
  }

  std::string config_;
  PolicySnapshot policy_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::PolicyWeights>> weights_;
  std::unique_ptr<dds::Writer<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Reader<msg::RolloutChunk>> chunks_;
  std::unique_ptr<dds::Reader<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Reader<msg::NodeStatus>> status_;
  std::optional<ChildProcess> node_;
};

TEST_F(ActorNodeTest, StepsTheSlotsItsWeightsGiveItAndRefusesOlderOrMalformedOnes) {
  ASSERT_TRUE(chunks_->WaitForWriters(1, 30s).ok());
  SendWeights(5, {{0, "actor-0", 120, FreshSlot(0)},
                  {1, "actor-9", 120, FreshSlot(1)},  // another actor's
                  {2, "actor-0", 120, FreshSlot(2)}});
  std::map<uint32_t, RolloutChunk> by_slot;
  for (int k = 0; k < 2; ++k) {
    msg::RolloutChunk m;
    ASSERT_TRUE(chunks_->TakeWithin(20s, &m).ok());
    by_slot[m.slot()] = FromMessage(m);
  }
  ASSERT_EQ(by_slot.size(), 2u);
  ASSERT_EQ(by_slot.count(1), 0u);
  for (const auto& [slot, c] : by_slot) {
    EXPECT_EQ(c.actor_id, "actor-0");
    EXPECT_EQ(c.policy_version, 5u);
    EXPECT_EQ(c.steps, 120);
    EXPECT_EQ(c.first_step, 0u);
    EXPECT_EQ(c.episode_step, 0u);
    EXPECT_EQ(c.end.steps, 120u);
    EXPECT_TRUE(c.Validate(11, 2).ok());
    for (int t = 0; t < 120; ++t) {
      EXPECT_EQ(c.truncated[t], (t + 1) % 50 == 0 ? 1 : 0) << t;  // 50-step episodes
      EXPECT_EQ(c.terminated[t], 0);
      if (t + 1 < 120 && !c.truncated[t]) {  // consecutive steps of one environment
        for (int i = 0; i < 11; ++i) EXPECT_EQ(c.next_obs[t * 11 + i], c.obs[(t + 1) * 11 + i]);
      }
    }
  }
  EXPECT_NE(by_slot[0].obs, by_slot[2].obs);  // two slots, two streams

  msg::RolloutChunk c;
  SendWeights(3, {{0, "actor-0", 120, FreshSlot(0)}});  // older than 5: refused
  EXPECT_EQ(WaitForCounter("stale_weights", 1), 1u);
  SlotState bad = by_slot[0].end;
  bad.physics.pop_back();  // not Reacher's state
  SendWeights(6, {{0, "actor-0", 30, bad}});
  EXPECT_EQ(WaitForCounter("malformed_weights", 1), 1u);
  policy_.params.resize(10);  // does not fit the network: refused
  SendWeights(7, {{0, "actor-0", 30, FreshSlot(0)}});
  EXPECT_EQ(WaitForCounter("malformed_weights", 2), 2u);
  EXPECT_FALSE(chunks_->TakeWithin(500ms, &c).ok());  // none stepped anything

  PpoLearnerOptions lo;
  lo.env = "reacher";
  lo.ppo.hidden = {16, 16};
  policy_ = std::move(PpoLearner::Create(lo)).value()->Policy(0);
  // slot 0 goes on from where its chunk ended: its episode at step 120 % 50 = 20
  SendWeights(8, {{0, "actor-0", 30, by_slot[0].end}});
  ASSERT_TRUE(chunks_->TakeWithin(20s, &c).ok());
  EXPECT_EQ(c.policy_version(), 8u);
  EXPECT_EQ(c.slot(), 0u);
  EXPECT_EQ(c.steps(), 30u);
  EXPECT_EQ(c.first_step(), 120u);
  EXPECT_EQ(c.episode_step(), 20u);
  EXPECT_EQ(WaitForCounter("policy_version", 8), 8u);
}

// request `number` of round 2: `wanted` states from two sample slots given as `work` says
msg::SampleRequest Request(uint64_t number, uint32_t wanted, std::vector<SampleWork> work) {
  SampleRequest r;
  r.round = 2;
  r.request = number;
  r.states_wanted = wanted;
  r.slots = 2;
  r.policy_version = 1;
  r.seed = 3;
  r.mixed_policy = true;
  r.states_per_episode = 5;
  r.work = std::move(work);
  r.frame_readers = 1;
  return ToMessage(r);
}

// Frames go out once readers of the request's frame_readers roles of the run are matched: a
// recorder reading frames is none of them (its frames would be the ones the labeler missed),
// nor is a second reader of a role already there (roles are counted, not endpoints).
TEST_F(ActorNodeTest, FramesWaitForTheRunsReadersNotForARecorder) {
  ASSERT_TRUE(frames_->WaitForWriters(1, 30s).ok());
  auto named = [this](const char* name) {
    dds::ParticipantOptions o = participant_->options();
    o.name = name;
    return std::move(dds::Participant::Create(o)).value();
  };
  auto recorder = named("recorder");
  auto recorded = std::move(dds::Reader<msg::LabelFrame>::Create(recorder.get())).value();
  ASSERT_TRUE(recorded->WaitForWriters(1, 30s).ok());
  auto second = named("learner");
  auto seconded = std::move(dds::Reader<msg::LabelFrame>::Create(second.get())).value();
  ASSERT_TRUE(seconded->WaitForWriters(1, 30s).ok());
  SendWeights(1);
  msg::SampleRequest r = Request(1, 25, {{0, "actor-9"}, {1, "actor-0"}});
  r.frame_readers(2);  // this test's "learner" and a labeler
  ASSERT_TRUE(requests_->Write(r).ok());
  msg::LabelFrame f;
  EXPECT_FALSE(frames_->TakeWithin(3s, &f).ok()) << "frames before the labeler was there";
  auto labeler = named("labeler");
  auto labelled = std::move(dds::Reader<msg::LabelFrame>::Create(labeler.get())).value();
  const EnvSpec* spec = *FindEnvSpec("reacher");
  for (int k = 0; k < 12; ++k) {
    ASSERT_TRUE(labelled->TakeWithin(20s, &f).ok()) << k;
    // a state of its slot, rendered, with the oracle reward of that state
    EXPECT_EQ(f.round(), 2u);
    EXPECT_EQ(f.actor_id(), "actor-0");
    EXPECT_EQ(f.state_id(), StateId(2, 1, static_cast<uint32_t>(k)));
    ASSERT_EQ(f.state().size(), 11u);
    const std::vector<double> state(f.state().begin(), f.state().end());
    EXPECT_NEAR(f.oracle_reward(), spec->oracle_reward(state.data()), 1e-4);
    auto image = DecodePng(f.image_png());
    ASSERT_TRUE(image.ok());
    EXPECT_EQ(image->width, 64);
    EXPECT_EQ(f.width(), 64);
    ASSERT_TRUE(frames_->TakeWithin(20s, &f).ok()) << k;
    ASSERT_TRUE(recorded->TakeWithin(20s, &f).ok()) << k;
  }
}

}  // namespace
}  // namespace clrvis
