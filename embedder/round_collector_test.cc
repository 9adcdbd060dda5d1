#include "embedder/round_collector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/sampling.h"

namespace clrvis {
namespace {

std::vector<uint8_t> Png(int size) {
  Image image;
  image.width = image.height = size;
  image.rgb.assign(static_cast<size_t>(size) * size * 3, 128);
  return *EncodePng(image);
}

// the j-th state of sample slot `slot` of `round`
uint64_t Id(uint32_t round, uint32_t slot, uint32_t j) { return StateId(round, slot, j); }

class RoundCollectorTest : public ::testing::Test {
 protected:
  RoundCollector c_{100, 2, std::chrono::milliseconds(1000), 3};
  const std::vector<uint8_t> png_ = Png(100);
  const std::vector<float> state_ = {0.5f, -1.f};
  RoundCollector::Clock::time_point t0_ = RoundCollector::Clock::now();
};

// frames that come before their round's request wait for it; older ones are dropped then
TEST_F(RoundCollectorTest, HoldsEarlyFramesAndDropsStaleOnes) {
  EXPECT_TRUE(c_.Add(3, Id(3, 0, 1), state_, png_, 0.1).ok());  // held
  EXPECT_TRUE(c_.Add(2, Id(2, 0, 0), state_, png_, 0.1).ok());  // held, older
  c_.Open(3, 4, 2, t0_);
  EXPECT_EQ(c_.have(), 1u);
  EXPECT_EQ(c_.counters().stale, 1u);
  EXPECT_FALSE(c_.Add(2, Id(2, 0, 1), state_, png_, 0.1).ok());  // stale now
  EXPECT_EQ(c_.Add(3, Id(3, 0, 1), state_, png_, 0.1).code(), StatusCode::kAlreadyExists);
  EXPECT_TRUE(c_.Add(3, Id(3, 1, 0), state_, png_, 0.1).ok());
  EXPECT_FALSE(c_.Complete());
  c_.Open(2, 10, 1, t0_);  // an old request changes nothing
  EXPECT_EQ(c_.round(), 3u);
}

TEST_F(RoundCollectorTest, RejectsMalformedFrames) {
  c_.Open(1, 5, 2, t0_);  // slot 0 has states 0..2, slot 1 states 0..1
  EXPECT_EQ(c_.Add(1, Id(1, 0, 0), {1.f}, png_, 0).code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(c_.Add(1, Id(1, 0, 1), {1.f, std::nanf("")}, png_, 0).ok());
  EXPECT_FALSE(c_.Add(1, Id(1, 0, 2), state_, {1, 2, 3}, 0).ok());
  EXPECT_FALSE(c_.Add(1, Id(1, 1, 0), state_, Png(64), 0).ok());
  // ids that are not the round's states: past a slot's share, a slot it does not have, another
  // round's
  EXPECT_FALSE(c_.Add(1, Id(1, 1, 2), state_, png_, 0).ok());
  EXPECT_FALSE(c_.Add(1, Id(1, 2, 0), state_, png_, 0).ok());
  EXPECT_FALSE(c_.Add(1, Id(0, 0, 0), state_, png_, 0).ok());
  EXPECT_EQ(c_.counters().malformed, 7u);
  EXPECT_EQ(c_.have(), 0u);
}

// complete when all wanted arrived; otherwise after the timeout, given the minimum
TEST_F(RoundCollectorTest, CompleteOrTimedOut) {
  c_.Open(1, 3, 1, t0_);
  for (uint32_t j = 0; j < 2; ++j) ASSERT_TRUE(c_.Add(1, Id(1, 0, j), state_, png_, 0).ok());
  EXPECT_FALSE(c_.TimedOut(t0_ + std::chrono::seconds(5)));  // below the minimum of 3
  ASSERT_TRUE(c_.Add(1, Id(1, 0, 2), state_, png_, 0).ok());
  EXPECT_TRUE(c_.Complete());
  const auto frames = c_.Take();
  EXPECT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[2].state_id, Id(1, 0, 2));
  EXPECT_FALSE(c_.open());
  EXPECT_FALSE(c_.Add(1, Id(1, 0, 0), state_, png_, 0).ok());  // the round is closed
  c_.Open(2, 10, 1, t0_);
  for (uint32_t j = 0; j < 3; ++j) ASSERT_TRUE(c_.Add(2, Id(2, 0, j), state_, png_, 0).ok());
  EXPECT_FALSE(c_.TimedOut(t0_ + std::chrono::milliseconds(500)));
  EXPECT_TRUE(c_.TimedOut(t0_ + std::chrono::milliseconds(1000)));
}

// without a timeout a round waits for every one of its frames
TEST(RoundCollectorWithoutTimeoutTest, WaitsForEveryFrame) {
  RoundCollector c(100, 2, std::chrono::milliseconds(0), 1);
  const auto t0 = RoundCollector::Clock::now();
  c.Open(0, 2, 1, t0);
  ASSERT_TRUE(c.Add(0, Id(0, 0, 0), {0.f, 0.f}, Png(100), 0).ok());
  EXPECT_FALSE(c.TimedOut(t0 + std::chrono::hours(24)));
  EXPECT_FALSE(c.Complete());
}

// the frames come out by state id whatever order the actors' frames arrived in
TEST_F(RoundCollectorTest, HandsOverByStateId) {
  c_.Open(1, 4, 2, t0_);
  for (uint64_t id : {Id(1, 1, 1), Id(1, 0, 0), Id(1, 1, 0), Id(1, 0, 1)}) {
    ASSERT_TRUE(c_.Add(1, id, state_, png_, 0).ok());
  }
  const auto frames = c_.Take();
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].state_id, Id(1, 0, 0));
  EXPECT_EQ(frames[1].state_id, Id(1, 0, 1));
  EXPECT_EQ(frames[2].state_id, Id(1, 1, 0));
  EXPECT_EQ(frames[3].state_id, Id(1, 1, 1));
}

}  // namespace
}  // namespace clrvis
