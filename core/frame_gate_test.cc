#include "core/frame_gate.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

TEST(FrameGateTest, WithoutSecurityEveryFramePasses) {
  FrameGate<int> gate;
  EXPECT_EQ(gate.Offer(1, "actor-0", "", 10), std::optional<int>(10));
  EXPECT_EQ(gate.Offer(1, "actor-9", "", 11), std::optional<int>(11));
  EXPECT_TRUE(gate.Announce("actor-0", "").empty());
  EXPECT_EQ(gate.refused(), 0u);
}

TEST(FrameGateTest, AFrameIsTakenOnlyFromTheIdentityItsActorBelongsTo) {
  FrameGate<int> gate;
  EXPECT_TRUE(gate.Announce("actor-0", "actor").empty());
  EXPECT_EQ(gate.Offer(1, "actor-0", "actor", 10), std::optional<int>(10));
  // another host's key speaking for actor-0: its frames and its statuses refused
  EXPECT_EQ(gate.Offer(1, "actor-0", "actor-host3", 66), std::nullopt);
  EXPECT_TRUE(gate.Announce("actor-0", "actor-host3").empty());
  EXPECT_EQ(gate.refused(), 2u);
  EXPECT_EQ(gate.held(), 0u);
}

TEST(FrameGateTest, AFrameBeforeItsActorsStatusIsHeldUntilIt) {
  FrameGate<int> gate;
  EXPECT_EQ(gate.Offer(2, "actor-0", "actor", 20), std::nullopt);
  EXPECT_EQ(gate.Offer(1, "actor-0", "actor", 10), std::nullopt);
  EXPECT_EQ(gate.Offer(1, "actor-0", "actor", 99), std::nullopt);  // a repeat replaces nothing
  EXPECT_EQ(gate.Offer(1, "actor-0", "actor-host3", 66), std::nullopt);
  EXPECT_EQ(gate.Offer(5, "actor-1", "actor", 50), std::nullopt);  // never announced: kept
  EXPECT_EQ(gate.held(), 4u);
  // actor-0's status: its own frames released in state order, the other identity's refused
  EXPECT_EQ(gate.Announce("actor-0", "actor"), (std::vector<int>{10, 20}));
  EXPECT_EQ(gate.refused(), 1u);
  EXPECT_EQ(gate.held(), 1u);
  EXPECT_TRUE(gate.Announce("actor-0", "actor").empty());  // nothing twice
}

TEST(FrameGateTest, AtMostKMaxHeldFramesAreHeld) {
  FrameGate<int> gate;
  for (uint64_t s = 0; s < FrameGate<int>::kMaxHeld + 10; ++s) {
    EXPECT_EQ(gate.Offer(s, "actor-x", "actor-host3", 1), std::nullopt);
  }
  EXPECT_EQ(gate.held(), FrameGate<int>::kMaxHeld);
  EXPECT_EQ(gate.refused(), 10u);
}

}  // namespace
}  // namespace clrvis
