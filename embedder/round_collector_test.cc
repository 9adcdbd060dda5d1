#include "embedder/round_collector.h"

#include <gtest/gtest.h>

#include <cmath>

namespace clrvis {
namespace {

std::vector<uint8_t> Png(int size) {
  Image image;
  image.width = image.height = size;
  image.rgb.assign(static_cast<size_t>(size) * size * 3, 128);
  return *EncodePng(image);
}

class RoundCollectorTest : public ::testing::Test {
 protected:
  RoundCollector c_{100, 2, std::chrono::milliseconds(1000), 3};
  const std::vector<uint8_t> png_ = Png(100);
  const std::vector<float> state_ = {0.5f, -1.f};
  RoundCollector::Clock::time_point t0_ = RoundCollector::Clock::now();
};

// frames that come before their round's request wait for it; older ones are dropped then
TEST_F(RoundCollectorTest, HoldsEarlyFramesAndDropsStaleOnes) {
  EXPECT_TRUE(c_.Add(3, 1, state_, png_, 0.1).ok());  // held
  EXPECT_TRUE(c_.Add(2, 2, state_, png_, 0.1).ok());  // held, older
  c_.Open(3, 4, t0_);
  EXPECT_EQ(c_.have(), 1u);
  EXPECT_EQ(c_.counters().stale, 1u);
  EXPECT_FALSE(c_.Add(2, 9, state_, png_, 0.1).ok());  // stale now
  EXPECT_EQ(c_.Add(3, 1, state_, png_, 0.1).code(), StatusCode::kAlreadyExists);
  EXPECT_TRUE(c_.Add(3, 5, state_, png_, 0.1).ok());
  EXPECT_FALSE(c_.Complete());
  c_.Open(2, 10, t0_);  // an old request changes nothing
  EXPECT_EQ(c_.round(), 3u);
}

TEST_F(RoundCollectorTest, RejectsMalformedFrames) {
  c_.Open(1, 5, t0_);
  EXPECT_EQ(c_.Add(1, 1, {1.f}, png_, 0).code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(c_.Add(1, 2, {1.f, std::nanf("")}, png_, 0).ok());
  EXPECT_FALSE(c_.Add(1, 3, state_, {1, 2, 3}, 0).ok());
  EXPECT_FALSE(c_.Add(1, 4, state_, Png(64), 0).ok());
  EXPECT_EQ(c_.counters().malformed, 4u);
  EXPECT_EQ(c_.have(), 0u);
}

// complete when all wanted arrived; otherwise after the timeout, given the minimum
TEST_F(RoundCollectorTest, CompleteOrTimedOut) {
  c_.Open(1, 3, t0_);
  for (uint64_t id = 0; id < 2; ++id) ASSERT_TRUE(c_.Add(1, id, state_, png_, 0).ok());
  EXPECT_FALSE(c_.TimedOut(t0_ + std::chrono::seconds(5)));  // below the minimum of 3
  ASSERT_TRUE(c_.Add(1, 7, state_, png_, 0).ok());
  EXPECT_TRUE(c_.Complete());
  const auto frames = c_.Take();
  EXPECT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[2].state_id, 7u);
  EXPECT_FALSE(c_.open());
  EXPECT_FALSE(c_.Add(1, 8, state_, png_, 0).ok());  // the round is closed
  c_.Open(2, 10, t0_);
  for (uint64_t id = 0; id < 3; ++id) ASSERT_TRUE(c_.Add(2, id, state_, png_, 0).ok());
  EXPECT_FALSE(c_.TimedOut(t0_ + std::chrono::milliseconds(500)));
  EXPECT_TRUE(c_.TimedOut(t0_ + std::chrono::milliseconds(1000)));
}

// the frames come out by state id whatever order the actors' frames arrived in
TEST_F(RoundCollectorTest, HandsOverByStateId) {
  c_.Open(1, 4, t0_);
  for (uint64_t id : {9, 2, 7, 4}) ASSERT_TRUE(c_.Add(1, id, state_, png_, 0).ok());
  const auto frames = c_.Take();
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].state_id, 2u);
  EXPECT_EQ(frames[1].state_id, 4u);
  EXPECT_EQ(frames[2].state_id, 7u);
  EXPECT_EQ(frames[3].state_id, 9u);
}

}  // namespace
}  // namespace clrvis
