// The embedder node as a real process over real DDS: a complete round gives a StateMap of
// exactly the round's valid frames (stale and malformed ones dropped); a round that stays
// short is built after its timeout from what arrived; SIGINT stops it cleanly.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <random>
#include <set>

#include "actors/renderer.h"
#include "core/dds/endpoint.h"
#include "core/dds/weights_msg.h"
#include "learner/reward_model.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

class EmbedderNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = testing::UniqueDomainId() + 10;
    config_ = ::testing::TempDir() + "/embedder_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(config_) << "env: {name: reacher}\n"
                              "embedder:\n"
                              "  encoder: {steps: 3, channels: [8, 8, 16], embedding_dim: 32}\n"
                              "  tsne: {perplexity: 10, iterations: 300}\n"
                              "  min_frames: 40\n"
                              "  round_timeout_s: 3\n";
    dds::ParticipantOptions o;
    o.domain_id = domain_;
    o.partition = testing::UniquePartition();
    participant_ = std::move(dds::Participant::Create(o)).value();
    requests_ = std::move(dds::Writer<msg::SampleRequest>::Create(participant_.get())).value();
    frames_ = std::move(dds::Writer<msg::LabelFrame>::Create(participant_.get())).value();
    maps_ = std::move(dds::Reader<msg::StateMap>::Create(participant_.get())).value();
    env_ = std::move(Env::Create("reacher")).value();
    renderer_ = std::move(Renderer::Create(env_->model(), 100, 100, "label")).value();
    ASSERT_TRUE(env_->Reset(0).ok());
  }

  msg::LabelFrame Frame(uint32_t round, uint64_t id) {
    double action[2] = {std::sin(0.1 * id), std::cos(0.07 * id)};
    StepResult r;
    EXPECT_TRUE(env_->Step(action, &r).ok());
    if (r.truncated) {
      EXPECT_TRUE(env_->Reset().ok());
    }
    Image image;
    EXPECT_TRUE(renderer_->Render(env_->data(), &image).ok());
    msg::LabelFrame f;
    f.round(round);
    f.state_id(id);
    f.actor_id("test");
    f.state(std::vector<float>(env_->obs(), env_->obs() + env_->obs_dim()));
    f.width(100);
    f.height(100);
    f.image_png(*EncodePng(image));
    f.oracle_reward(env_->OracleReward());
    return f;
  }

  void Request(uint32_t round, uint32_t wanted) {
    msg::SampleRequest r;
    r.round(round);
    r.states_wanted(wanted);
    ASSERT_TRUE(requests_->Write(r).ok());
  }

  int domain_ = 0;
  std::string config_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Writer<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Reader<msg::StateMap>> maps_;
  std::unique_ptr<Env> env_;
  std::unique_ptr<Renderer> renderer_;
};

TEST_F(EmbedderNodeTest, PublishesTheMapOfEachRound) {
  auto node = testing::StartProcess({testing::BuiltProgram("deploy/clrvis"), "embedder", "--config",
                                     config_, "--domain", std::to_string(domain_), "--partition",
                                     testing::UniquePartition()});
  ASSERT_TRUE(node.has_value());
  ASSERT_TRUE(frames_->WaitForReaders(1, 30s).ok());
  ASSERT_TRUE(requests_->WaitForReaders(1, 30s).ok());

  // round 1: late frames of round 0, one frame with a broken image, a repeat, 60 good frames
  Request(1, 60);
  std::this_thread::sleep_for(200ms);
  for (uint64_t id = 9000; id < 9005; ++id) ASSERT_TRUE(frames_->Write(Frame(0, id)).ok());
  msg::LabelFrame broken = Frame(1, 5000);
  broken.image_png(std::vector<uint8_t>(100, 7));
  ASSERT_TRUE(frames_->Write(broken).ok());
  std::set<uint64_t> good;
  for (uint64_t id = 1000; id < 1060; ++id) {
    const msg::LabelFrame f = Frame(1, id);
    ASSERT_TRUE(frames_->Write(f).ok());
    if (id == 1000) {
      ASSERT_TRUE(frames_->Write(f).ok());  // delivered twice
    }
    good.insert(id);
  }
  msg::StateMap map;
  ASSERT_TRUE(maps_->TakeWithin(60s, &map).ok());
  EXPECT_EQ(map.round(), 1u);
  EXPECT_EQ(std::set<uint64_t>(map.state_ids().begin(), map.state_ids().end()), good);
  ASSERT_EQ(map.xy().size(), 120u);
  for (float v : map.xy()) EXPECT_TRUE(std::isfinite(v));

  // a reward model arrives (its embedding joins the map), then an older version (dropped)
  RewardModelConfig shape;
  shape.hidden = {16, 8};
  RewardModel model(11, shape, 1);
  auto weights =
      std::move(dds::Writer<msg::RewardModelWeights>::Create(participant_.get())).value();
  ASSERT_TRUE(weights->WaitForReaders(1, 30s).ok());
  ASSERT_TRUE(weights->Write(ToMessage(model.Weights(5, 1))).ok());
  std::this_thread::sleep_for(500ms);  // taken by the node (keep-last 1: a later write replaces)
  ASSERT_TRUE(weights->Write(ToMessage(model.Weights(4, 1))).ok());
  std::this_thread::sleep_for(300ms);

  // round 2 stays short: after its 3 s timeout the 50 frames that came are mapped
  Request(2, 80);
  std::this_thread::sleep_for(200ms);
  for (uint64_t id = 2000; id < 2050; ++id) ASSERT_TRUE(frames_->Write(Frame(2, id)).ok());
  ASSERT_TRUE(maps_->TakeWithin(60s, &map).ok());
  EXPECT_EQ(map.round(), 2u);
  EXPECT_EQ(map.state_ids().size(), 50u);
  EXPECT_EQ(map.reward_model_version(), 5u);

  node->Signal(SIGINT);
  EXPECT_EQ(node->Wait(20s), std::optional<int>(0));
}

}  // namespace
}  // namespace clrvis
