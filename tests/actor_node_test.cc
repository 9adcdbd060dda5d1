// The actor node as a real process over real DDS, driven by this test as its learner: it steps
// exactly the rollout its weights ask for, as chunks of one environment's consecutive steps; it
// refuses older and malformed weights (and counts them in its NodeStatus); on a SampleRequest
// it renders and publishes its share of the round's states with ids from the request.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "actors/env_spec.h"
#include "core/dds/endpoint.h"
#include "core/dds/node_status_msg.h"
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
    std::ofstream(config_) << "env: {name: reacher}\nrender: {width: 64, height: 64}\n";
    dds::ParticipantOptions o;
    o.domain_id = domain;
    o.partition = testing::UniquePartition();
    participant_ = std::move(dds::Participant::Create(o)).value();
    weights_ = std::move(dds::Writer<msg::PolicyWeights>::Create(participant_.get())).value();
    requests_ = std::move(dds::Writer<msg::SampleRequest>::Create(participant_.get())).value();
    chunks_ = std::move(dds::Reader<msg::RolloutChunk>::Create(participant_.get())).value();
    frames_ = std::move(dds::Reader<msg::LabelFrame>::Create(participant_.get())).value();
    status_ = std::move(dds::Reader<msg::NodeStatus>::Create(participant_.get())).value();
    auto started =
        testing::StartProcess({testing::BuiltProgram("deploy/clrvis"), "actor", "--config", config_,
                               "--domain", std::to_string(domain), "--partition",
                               testing::UniquePartition(), "--id", "actor-0", "--envs", "2"});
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
  void SendWeights(uint64_t version, uint32_t rollout_steps) {
    policy_.version = version;
    ASSERT_TRUE(weights_->Write(ToMessage(policy_, rollout_steps)).ok());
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

TEST_F(ActorNodeTest, StepsTheRolloutItsWeightsAskForAndRefusesOlderOrMalformedOnes) {
  ASSERT_TRUE(chunks_->WaitForWriters(1, 30s).ok());
  SendWeights(5, 120);
  std::map<uint32_t, msg::RolloutChunk> by_env;
  for (int k = 0; k < 2; ++k) {
    msg::RolloutChunk c;
    ASSERT_TRUE(chunks_->TakeWithin(20s, &c).ok());
    by_env[c.env_index()] = c;
  }
  ASSERT_EQ(by_env.size(), 2u);
  for (const auto& [e, c] : by_env) {
    EXPECT_EQ(c.actor_id(), "actor-0");
    EXPECT_EQ(c.policy_version(), 5u);
    EXPECT_EQ(c.steps(), 120u);
    EXPECT_EQ(c.episode_step(), 0u);
    ASSERT_EQ(c.obs().size(), 120u * 11);
    ASSERT_EQ(c.next_obs().size(), 120u * 11);
    ASSERT_EQ(c.actions().size(), 120u * 2);
    ASSERT_EQ(c.log_probs().size(), 120u);
    for (uint32_t t = 0; t < 120; ++t) {
      EXPECT_EQ(c.truncated()[t], (t + 1) % 50 == 0 ? 1 : 0) << t;  // 50-step episodes
      EXPECT_EQ(c.terminated()[t], 0);
      EXPECT_TRUE(std::isfinite(c.log_probs()[t]));
      if (t + 1 < 120 && !c.truncated()[t]) {  // consecutive steps of one environment
        for (int i = 0; i < 11; ++i) EXPECT_EQ(c.next_obs()[t * 11 + i], c.obs()[(t + 1) * 11 + i]);
      }
    }
  }
  EXPECT_NE(by_env[0].obs(), by_env[1].obs());  // two environments, two seeds

  msg::RolloutChunk c;
  SendWeights(3, 120);  // older than 5: refused
  EXPECT_EQ(WaitForCounter("stale_weights", 1), 1u);
  policy_.params.resize(10);  // does not fit the network: refused
  SendWeights(7, 120);
  EXPECT_EQ(WaitForCounter("malformed_weights", 1), 1u);
  EXPECT_FALSE(chunks_->TakeWithin(500ms, &c).ok());  // neither stepped anything

  PpoLearnerOptions lo;
  lo.env = "reacher";
  lo.ppo.hidden = {16, 16};
  policy_ = std::move(PpoLearner::Create(lo)).value()->Policy(0);
  SendWeights(8, 30);  // episodes go on where the last chunk ended: step 120 % 50 = 20
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(chunks_->TakeWithin(20s, &c).ok());
    EXPECT_EQ(c.policy_version(), 8u);
    EXPECT_EQ(c.steps(), 30u);
    EXPECT_EQ(c.episode_step(), 20u);
  }
  EXPECT_EQ(WaitForCounter("policy_version", 8), 8u);
}

TEST_F(ActorNodeTest, SamplesItsShareOfARoundWithTheRequestsIds) {
  ASSERT_TRUE(frames_->WaitForWriters(1, 30s).ok());
  SendWeights(1, 0);
  msg::SampleRequest r;
  r.round(2);
  r.states_wanted(25);
  r.policy_version(1);
  r.seed(3);
  r.mixed_policy(true);
  r.states_per_episode(5);
  r.actor_ids({"actor-9", "actor-0"});  // this actor is second: 12 of the 25
  r.first_state_id(uint64_t{1} << 33);
  r.frame_readers(1);
  ASSERT_TRUE(requests_->Write(r).ok());
  const EnvSpec* spec = *FindEnvSpec("reacher");
  std::set<uint64_t> ids;
  for (int k = 0; k < 12; ++k) {
    msg::LabelFrame f;
    ASSERT_TRUE(frames_->TakeWithin(20s, &f).ok()) << k;
    EXPECT_EQ(f.round(), 2u);
    EXPECT_EQ(f.actor_id(), "actor-0");
    ids.insert(f.state_id());
    ASSERT_EQ(f.state().size(), 11u);
    const std::vector<double> state(f.state().begin(), f.state().end());
    EXPECT_NEAR(f.oracle_reward(), spec->oracle_reward(state.data()), 1e-4);
    auto image = DecodePng(f.image_png());
    ASSERT_TRUE(image.ok());
    EXPECT_EQ(image->width, 64);
    EXPECT_EQ(f.width(), 64);
  }
  std::set<uint64_t> want;
  for (uint64_t k = 0; k < 12; ++k) want.insert((uint64_t{1} << 33) + (uint64_t{1} << 24) + k);
  EXPECT_EQ(ids, want);
  msg::LabelFrame extra;
  EXPECT_FALSE(frames_->TakeWithin(1s, &extra).ok());  // its share, no more
  ASSERT_TRUE(requests_->Write(r).ok());               // the same round again: ignored
  EXPECT_FALSE(frames_->TakeWithin(1s, &extra).ok());
}

// The learner lost an actor mid-round and asks for the states it owed with another request of
// the round (a higher first id): this actor takes it after its own share, with its ids.
TEST_F(ActorNodeTest, TakesAnotherRequestOfTheRoundAfterItsOwnShare) {
  ASSERT_TRUE(frames_->WaitForWriters(1, 30s).ok());
  SendWeights(1, 0);
  const uint64_t first = uint64_t{1} << 33, more = first + (uint64_t{1} << 32);
  msg::SampleRequest r;
  r.round(2);
  r.states_wanted(20);
  r.policy_version(1);
  r.seed(3);
  r.mixed_policy(true);
  r.states_per_episode(5);
  r.actor_ids({"actor-0"});
  r.first_state_id(first);
  r.frame_readers(1);
  ASSERT_TRUE(requests_->Write(r).ok());
  msg::SampleRequest again = r;
  again.states_wanted(7);
  again.seed(4);
  again.actor_ids({"actor-0", "actor-9"});  // this actor is first: 4 of the 7
  again.first_state_id(more);
  ASSERT_TRUE(requests_->Write(again).ok());
  std::vector<uint64_t> ids;
  for (int k = 0; k < 24; ++k) {
    msg::LabelFrame f;
    ASSERT_TRUE(frames_->TakeWithin(20s, &f).ok()) << k;
    EXPECT_EQ(f.round(), 2u);
    ids.push_back(f.state_id());
  }
  std::vector<uint64_t> want;
  for (uint64_t k = 0; k < 20; ++k) want.push_back(first + k);
  for (uint64_t k = 0; k < 4; ++k) want.push_back(more + k);
  EXPECT_EQ(ids, want);  // the first request's share, then the second's
  msg::LabelFrame extra;
  EXPECT_FALSE(frames_->TakeWithin(1s, &extra).ok());
  ASSERT_TRUE(requests_->Write(r).ok());  // an older request of the round: ignored
  EXPECT_FALSE(frames_->TakeWithin(1s, &extra).ok());
}

}  // namespace
}  // namespace clrvis
