// EmbedderLoop without DDS, on a manual clock (the states-only maps of a DRLHP run: no encoder,
// no t-SNE, so each test takes milliseconds; the maps with positions are the process tests'):
// a round's map once all its frames came, in state-id order, and the same map again for a
// repeated request of that round; a round that times out is built with what came and counted
// unrepeatable; a round waits for the reward model its request names, DEGRADED after 10 s;
// reward models that are not newer or do not fit are dropped; a map that cannot be made durable
// is the loop's failure; a loop made again on its checkpoint goes on as one that never stopped.
#include "embedder/embedder_loop.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "core/image.h"

namespace clrvis {
namespace {

struct Sent : EmbedderOutputs {
  Status SendMap(const StateMap& map) override {
    maps.push_back(map);
    return Status::Ok();
  }
  void Building(const NodeReport& report) override { building.push_back(report.detail); }
  std::vector<StateMap> maps;
  std::vector<std::string> building;
};

std::vector<uint8_t> Png() {
  Image image;
  image.width = image.height = 100;
  image.rgb.assign(100 * 100 * 3, 128);
  return *EncodePng(image);
}

SampleRequest Request(uint32_t round, uint32_t wanted, uint64_t reward_model = 0) {
  SampleRequest r;
  r.round = round;
  r.request = round + 1;
  r.states_wanted = wanted;
  r.slots = 2;
  r.reward_model_version = reward_model;
  return r;
}

class EmbedderLoopTest : public ::testing::Test {
 protected:
  std::unique_ptr<EmbedderLoop> Make(double round_timeout_s = 0, std::string checkpoint = "") {
    EmbedderLoopOptions o;
    o.env = "reacher";
    o.positions = false;
    o.config.round_timeout_s = round_timeout_s;
    o.config.min_frames = 10;
    o.checkpoint = std::move(checkpoint);
    return std::move(EmbedderLoop::Create(o, &clock_)).value();
  }
  // the frames of round `round`'s slots 0 and 1, `per_slot` each, slot 1's first
  void Frames(EmbedderLoop* loop, uint32_t round, uint32_t per_slot) {
    for (uint32_t slot : {1u, 0u}) {
      for (uint32_t j = 0; j < per_slot; ++j) {
        LabelFrame f;
        f.round = round;
        f.state_id = StateId(round, slot, j);
        f.state.assign(11, 0.1f);
        f.image_png = png_;
        f.oracle_reward = -0.5;
        loop->OnFrame(f);
      }
    }
  }

  ManualClock clock_;
  Sent sent_;
  const std::vector<uint8_t> png_ = Png();
};

TEST_F(EmbedderLoopTest, ARoundsMapGoesOutOnceItsFramesCameInStateIdOrder) {
  auto loop = Make();
  EXPECT_EQ(loop->Report().detail, "waiting for the first round");
  EXPECT_TRUE(loop->fresh());
  loop->OnRequest(Request(0, 40), &sent_);
  Frames(loop.get(), 0, 15);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_TRUE(sent_.maps.empty());
  EXPECT_EQ(loop->Report().detail, "round 0: collecting frames, 30 of 40");
  EXPECT_FALSE(loop->fresh());
  Frames(loop.get(), 0, 20);  // the first 15 of each slot again: repeated
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  ASSERT_EQ(sent_.maps.size(), 1u);
  const StateMap& map = sent_.maps[0];
  EXPECT_EQ(map.state_ids.size(), 40u);
  EXPECT_TRUE(std::is_sorted(map.state_ids.begin(), map.state_ids.end()));
  EXPECT_TRUE(map.xy.empty());  // states only
  ASSERT_EQ(sent_.building.size(), 1u);
  EXPECT_EQ(sent_.building[0], "round 0: building the map of 40 frames");
  NodeReport r = loop->Report();
  EXPECT_EQ(r.health, Health::kOk);
  EXPECT_EQ(r.detail, "round 0's map published; waiting for the next round");
  EXPECT_EQ(*r.Counter("repeated_frames"), 30u);
  EXPECT_EQ(*r.Counter("unrepeatable_maps"), 0u);
  // the round asked again (a resumed learner): the same map again
  loop->OnRequest(Request(0, 40), &sent_);
  ASSERT_EQ(sent_.maps.size(), 2u);
  EXPECT_EQ(sent_.maps[1].state_ids, map.state_ids);
  EXPECT_EQ(loop->maps_published(), 2);
}

TEST_F(EmbedderLoopTest, ARoundThatTimesOutIsBuiltWithWhatCameAndCountedUnrepeatable) {
  auto loop = Make(/*round_timeout_s=*/60);
  loop->OnRequest(Request(0, 40), &sent_);
  Frames(loop.get(), 0, 10);
  clock_.Advance(59);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_TRUE(sent_.maps.empty());
  clock_.Advance(2);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  ASSERT_EQ(sent_.maps.size(), 1u);
  EXPECT_EQ(sent_.maps[0].state_ids.size(), 20u);
  const NodeReport r = loop->Report();
  EXPECT_EQ(r.health, Health::kDegraded);
  EXPECT_NE(r.detail.find("round 0's map is not what a repeated run would build (20 of 40 "
                          "frames came)"),
            std::string::npos)
      << r.detail;
  EXPECT_EQ(*r.Counter("timed_out_rounds"), 1u);
  EXPECT_EQ(*r.Counter("unrepeatable_maps"), 1u);
}

TEST_F(EmbedderLoopTest, ARoundWaitsForTheRewardModelItsRequestNames) {
  auto loop = Make();
  loop->OnRequest(Request(1, 20, /*reward_model=*/3), &sent_);
  Frames(loop.get(), 1, 10);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_TRUE(sent_.maps.empty());
  NodeReport r = loop->Report();
  EXPECT_EQ(r.detail, "round 1: its frames came; waiting for reward model v3 (have v0)");
  EXPECT_EQ(r.health, Health::kOk);
  clock_.Advance(11);
  ASSERT_TRUE(loop->Tick(&sent_).ok());
  EXPECT_EQ(loop->Report().health, Health::kDegraded);  // 10 s late
  // models that cannot be it are dropped and counted
  loop->OnRewardModel(3, InvalidArgument("not a model"));
  RewardNetWeights wrong;
  wrong.spec.input = 5;  // not Reacher's observation
  loop->OnRewardModel(3, wrong);
  EXPECT_EQ(*loop->Report().Counter("dropped_reward_models"), 2u);
  EXPECT_TRUE(sent_.maps.empty());
}

TEST_F(EmbedderLoopTest, AMapThatCannotBeMadeDurableIsTheLoopsFailure) {
  auto loop = Make(0, "/proc/no-such-folder/embedder.ckpt");
  loop->OnRequest(Request(0, 20), &sent_);
  Frames(loop.get(), 0, 10);
  const Status s = loop->Tick(&sent_);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("round 0's map: "), std::string::npos) << s.message();
  EXPECT_TRUE(sent_.maps.empty());  // nothing goes out that is not in the checkpoint
  const NodeReport r = loop->Report();
  EXPECT_EQ(r.health, Health::kDegraded);
  EXPECT_EQ(r.detail.rfind("stopping: round 0's map: ", 0), 0u) << r.detail;
  EXPECT_FALSE(loop->Tick(&sent_).ok());
}

// A loop made again on its checkpoint (a restarted embedder) goes on as one that never stopped:
// the round it had mapped, asked again, is the same map at once, its frames stale now; the next
// round's map is the uninterrupted loop's, float for float (with positions: the encoder and
// t-SNE, tiny).
TEST_F(EmbedderLoopTest, ALoopMadeAgainOnItsCheckpointGoesOnAsOneThatNeverStopped) {
  EmbedderLoopOptions o;
  o.env = "reacher";
  o.config.min_frames = 10;
  o.config.threads = 1;
  o.config.map.encoder.steps = 2;
  o.config.map.encoder.channels = {4, 4, 8};
  o.config.map.encoder.embedding_dim = 8;
  o.config.map.encoder.batch_size = 10;
  o.config.map.tsne.perplexity = 5;
  o.config.map.tsne.iterations = 100;
  o.config.map.tsne.exaggeration_iterations = 50;
  o.config.map.pca_dim = 8;
  auto varied = [](uint64_t id) {  // a frame of its own for each state
    Image image;
    image.width = image.height = 100;
    image.rgb.resize(100 * 100 * 3);
    for (size_t i = 0; i < image.rgb.size(); ++i) {
      image.rgb[i] = static_cast<uint8_t>((i * 7 + id * 131) % 251);
    }
    return *EncodePng(image);
  };
  auto round = [&](EmbedderLoop* loop, Sent* sent, uint32_t r) -> StateMap {
    loop->OnRequest(Request(r, 20), sent);
    for (uint32_t slot : {0u, 1u}) {
      for (uint32_t j = 0; j < 10; ++j) {
        LabelFrame f;
        f.round = r;
        f.state_id = StateId(r, slot, j);
        f.state.assign(11, 0.01f * static_cast<float>(j + 10 * slot));
        f.image_png = varied(f.state_id);
        loop->OnFrame(f);
      }
    }
    EXPECT_TRUE(loop->Tick(sent).ok());
    EXPECT_FALSE(sent->maps.empty()) << "round " << r;
    return sent->maps.empty() ? StateMap{} : sent->maps.back();
  };
  Sent straight_out;
  auto straight = std::move(EmbedderLoop::Create(o, &clock_)).value();
  const StateMap first = round(straight.get(), &straight_out, 1);
  const StateMap second = round(straight.get(), &straight_out, 2);
  ASSERT_EQ(first.xy.size(), 40u);

  o.checkpoint = ::testing::TempDir() + "/embedder_loop_" + std::to_string(getpid()) + ".ckpt";
  std::remove(o.checkpoint.c_str());
  {
    Sent out;
    auto stopped = std::move(EmbedderLoop::Create(o, &clock_)).value();
    EXPECT_EQ(round(stopped.get(), &out, 1), first);
  }
  Sent out;
  auto again = std::move(EmbedderLoop::Create(o, &clock_)).value();
  EXPECT_FALSE(again->fresh());
  again->OnRequest(Request(1, 20), &out);  // round 1 asked again: the same map, at once
  ASSERT_EQ(out.maps.size(), 1u);
  EXPECT_EQ(out.maps[0], first);
  EXPECT_EQ(round(again.get(), &out, 2), second);
  std::remove(o.checkpoint.c_str());
}

}  // namespace
}  // namespace clrvis
