// The embedder node as a real process over real DDS (what it decides is embedder/embedder_loop.h's,
// unit-tested there on a manual clock): a complete round gives a StateMap of exactly the round's
// valid frames (stale, malformed and foreign ones dropped); a round that stays short is built
// after its timeout from what arrived; a round's map waits for the reward model its request
// names; SIGINT stops it cleanly; a map it cannot write or checkpoint stops the process with
// the reason (exit 1), never a map that stalls.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <map>
#include <random>
#include <set>

#include "actors/renderer.h"
#include "core/dds/endpoint.h"
#include "core/dds/weights_msg.h"
#include "core/sampling.h"
#include "learner/reward_model.h"
#include "tests/support/processes.h"
#include "tests/support/status_watch.h"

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
                              "  round_timeout_s: 5\n"
                              "dds: {discovery_deadline_s: 0}\n";  // the test plays its peers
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
    watch_ = std::make_unique<testing::StatusWatch>(domain_, testing::UniquePartition());
  }

  // the j-th state of round `round` (one sample slot); the same frame every time it is asked for
  msg::LabelFrame Frame(uint32_t round, uint32_t j) {
    const uint64_t id = StateId(round, 0, j);
    auto it = made_.find(id);
    if (it == made_.end()) it = made_.emplace(id, Make(round, id)).first;
    return it->second;
  }
  msg::LabelFrame Make(uint32_t round, uint64_t id) {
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

  void Request(uint32_t round, uint32_t wanted, uint64_t reward_model_version = 0) {
    // the round's frames rendered before it opens: its timeout runs from the request
    for (uint32_t j = 0; j < wanted; ++j) Frame(round, j);
    msg::SampleRequest r;
    r.round(round);
    r.request(++requests_sent_);
    r.states_wanted(wanted);
    r.slots(1);
    r.reward_model_version(reward_model_version);
    ASSERT_TRUE(requests_->Write(r).ok());
  }
  // Waits until the node says it collects round `round`'s `wanted` frames: what is sent after
  // is of the round it opened.
  void WaitForRound(uint32_t round, uint32_t wanted) {
    ASSERT_TRUE(watch_->WaitFor(
        "embedder",
        [&](const NodeReport& r) {
          return r.round == round && r.Counter("round_frames_wanted") == uint64_t{wanted};
        },
        60s))
        << "round " << round << ": " << watch_->last("embedder").detail;
  }
  // Waits until the node's counter `name` is `value`.
  void WaitForCounter(const std::string& name, uint64_t value) {
    ASSERT_TRUE(watch_->WaitFor(
        "embedder", [&](const NodeReport& r) { return r.Counter(name) == value; }, 60s))
        << name << " " << value << ": " << watch_->last("embedder").detail;
  }
  // An embedder process; the requests before it are not in the history it gets (a new writer,
  // as a resumed run's learner is a new process).
  ChildProcess Start(std::vector<std::string> extra = {}) {
    requests_.reset();
    requests_ = std::move(dds::Writer<msg::SampleRequest>::Create(participant_.get())).value();
    std::vector<std::string> argv = {testing::BuiltProgram("deploy/clrvis"),
                                     "embedder",
                                     "--config",
                                     config_,
                                     "--domain",
                                     std::to_string(domain_),
                                     "--partition",
                                     testing::UniquePartition()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto node = testing::StartProcess(argv);
    EXPECT_TRUE(node.has_value());
    EXPECT_TRUE(frames_->WaitForReaders(1, 30s).ok());
    EXPECT_TRUE(requests_->WaitForReaders(1, 30s).ok());
    return std::move(*node);
  }

  int domain_ = 0;
  std::string config_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Writer<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Reader<msg::StateMap>> maps_;
  std::unique_ptr<testing::StatusWatch> watch_;  // the node's NodeStatus
  std::unique_ptr<Env> env_;
  std::unique_ptr<Renderer> renderer_;
  std::map<uint64_t, msg::LabelFrame> made_;
  uint64_t requests_sent_ = 0;
};

TEST_F(EmbedderNodeTest, PublishesTheMapOfEachRound) {
  ChildProcess node = Start();
  // round 1: late frames of round 0, a frame with a broken image, one that is not the round's,
  // a repeat, 60 good frames
  Request(1, 60);
  WaitForRound(1, 60);
  for (uint32_t j = 0; j < 5; ++j) ASSERT_TRUE(frames_->Write(Frame(0, j)).ok());
  msg::LabelFrame broken = Frame(1, 0);
  broken.image_png(std::vector<uint8_t>(100, 7));
  ASSERT_TRUE(frames_->Write(broken).ok());
  ASSERT_TRUE(frames_->Write(Frame(1, 60)).ok());  // past the round's 60
  std::set<uint64_t> good;
  for (uint32_t j = 0; j < 60; ++j) {
    const msg::LabelFrame f = Frame(1, j);
    ASSERT_TRUE(frames_->Write(f).ok());
    if (j == 0) {
      ASSERT_TRUE(frames_->Write(f).ok());  // delivered twice
    }
    good.insert(f.state_id());
  }
  msg::StateMap map;
  ASSERT_TRUE(maps_->TakeWithin(60s, &map).ok());
  EXPECT_EQ(map.round(), 1u);
  EXPECT_EQ(std::set<uint64_t>(map.state_ids().begin(), map.state_ids().end()), good);
  ASSERT_EQ(map.xy().size(), 120u);
  for (float v : map.xy()) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(map.reward_model_version(), 0u);

  // a reward model arrives, then an older version (dropped)
  RewardModelConfig shape;
  shape.hidden = {16, 8};
  RewardModel model(11, shape, 1);
  auto weights =
      std::move(dds::Writer<msg::RewardModelWeights>::Create(participant_.get())).value();
  ASSERT_TRUE(weights->WaitForReaders(1, 30s).ok());
  ASSERT_TRUE(weights->Write(ToMessage(model.Weights(5, 1))).ok());
  WaitForCounter("reward_model_version", 5);  // taken (keep-last 1: a later write replaces)
  ASSERT_TRUE(weights->Write(ToMessage(model.Weights(4, 1))).ok());
  WaitForCounter("dropped_reward_models", 1);

  // round 2 names that model and stays short: after its 5 s timeout the 50 frames that came
  // are mapped, the model's embedding joined
  Request(2, 80, 5);
  WaitForRound(2, 80);
  for (uint32_t j = 0; j < 50; ++j) ASSERT_TRUE(frames_->Write(Frame(2, j)).ok());
  ASSERT_TRUE(maps_->TakeWithin(60s, &map).ok());
  EXPECT_EQ(map.round(), 2u);
  EXPECT_EQ(map.state_ids().size(), 50u);
  EXPECT_EQ(map.reward_model_version(), 5u);

  // round 3 names a model that has not come: its complete round waits for it
  Request(3, 45, 6);
  WaitForRound(3, 45);
  for (uint32_t j = 0; j < 45; ++j) ASSERT_TRUE(frames_->Write(Frame(3, j)).ok());
  EXPECT_FALSE(maps_->TakeWithin(2s, &map).ok());
  ASSERT_TRUE(weights->Write(ToMessage(model.Weights(6, 2))).ok());
  ASSERT_TRUE(maps_->TakeWithin(60s, &map).ok());
  EXPECT_EQ(map.round(), 3u);
  EXPECT_EQ(map.reward_model_version(), 6u);

  node.Signal(SIGINT);
  EXPECT_EQ(node.Wait(20s), std::optional<int>(0));
}

// A map that cannot be made durable (its CSV, its checkpoint) is not published and stops the
// node with the reason (exit 1; `clrvis run` then stops the run saying so, and --resume
// continues): the learner would otherwise wait for a map that never comes.
TEST_F(EmbedderNodeTest, AMapThatCannotBeWrittenStopsTheNodeWithTheReason) {
  // the maps' folder is there when the node starts (it checks), and a file by the time the
  // round's map is written; the checkpoint's folder is a file from the start
  const std::string maps = ::testing::TempDir() + "/embedder_maps_" + std::to_string(getpid());
  for (const std::vector<std::string>& where :
       {std::vector<std::string>{"--map-dir", maps},
        std::vector<std::string>{"--checkpoint", "/dev/null/embedder.ckpt"}}) {
    std::system(("rm -rf " + maps + " && mkdir -p " + maps).c_str());
    ChildProcess node = Start(where);
    std::system(("rm -rf " + maps + " && touch " + maps).c_str());
    Request(0, 45);
    for (uint32_t j = 0; j < 45; ++j) ASSERT_TRUE(frames_->Write(Frame(0, j)).ok());
    EXPECT_EQ(node.Wait(120s), std::optional<int>(1)) << where[0];
    msg::StateMap map;
    EXPECT_FALSE(maps_->TakeWithin(1s, &map).ok()) << where[0] << ": a map went out";
  }
  std::remove(maps.c_str());
}

}  // namespace
}  // namespace clrvis
