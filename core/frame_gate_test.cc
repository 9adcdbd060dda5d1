#include "core/frame_gate.h"

#include <gtest/gtest.h>

#include "core/sampling.h"

namespace clrvis {
namespace {

using Work = std::vector<SampleWork>;

TEST(FrameGateTest, WithoutSecurityEveryFramePasses) {
  FrameGate<int> gate;
  EXPECT_EQ(gate.Offer(1, "actor-0", "", 10), std::optional<int>(10));
  EXPECT_EQ(gate.Offer(StateId(3, 7, 0), "actor-9", "", 11), std::optional<int>(11));
  EXPECT_TRUE(gate.Deal(0, Work{{0, "actor-0", ""}}).empty());
  EXPECT_EQ(gate.refused(), 0u);
}

TEST(FrameGateTest, AFrameIsTakenOnlyUnderTheIdentityTheLearnerDealtItsSlotUnder) {
  FrameGate<int> gate;
  EXPECT_TRUE(gate.Deal(0, Work{{0, "actor-0", "actor"}}).empty());
  EXPECT_EQ(gate.Offer(1, "actor-0", "actor", 10), std::optional<int>(10));
  // another host's key speaking for actor-0: refused at once
  EXPECT_EQ(gate.Offer(1, "actor-0", "actor-host3", 66), std::nullopt);
  EXPECT_EQ(gate.Offer(2, "actor-0", "actor-host3", 67), std::nullopt);
  EXPECT_EQ(gate.refused(), 2u);
  EXPECT_EQ(gate.impersonations(), 2u);
  EXPECT_EQ(gate.held(), 0u);
  // a deal naming an identity longer than any of ours is not kept: its frames stay held
  const std::string long_name(FrameGate<int>::kMaxName + 1, 'x');
  EXPECT_TRUE(gate.Deal(0, Work{{1, "actor-1", long_name}}).empty());
  EXPECT_EQ(gate.Offer(StateId(0, 1, 0), "actor-1", long_name, 7), std::nullopt);
  EXPECT_EQ(gate.held(), 1u);
}

TEST(FrameGateTest, AFrameBeforeTheRequestDealingItsSlotIsHeldUntilIt) {
  FrameGate<int> gate;
  EXPECT_EQ(gate.Offer(2, "actor-0", "actor", 20), std::nullopt);
  EXPECT_EQ(gate.Offer(1, "actor-0", "actor", 10), std::nullopt);
  EXPECT_EQ(gate.Offer(1, "actor-0", "actor", 99), std::nullopt);  // a repeat replaces nothing
  EXPECT_EQ(gate.Offer(1, "actor-0", "actor-host3", 66), std::nullopt);
  EXPECT_EQ(gate.Offer(StateId(0, 1, 5), "actor-1", "actor", 50), std::nullopt);  // slot 1
  EXPECT_EQ(gate.held(), 4u);
  // the request: actor-0's own frames released in state order, the other identity's refused,
  // actor-1's of a slot not dealt kept
  EXPECT_EQ(gate.Deal(0, Work{{0, "actor-0", "actor"}}), (std::vector<int>{10, 20}));
  EXPECT_EQ(gate.refused(), 1u);
  EXPECT_EQ(gate.impersonations(), 1u);
  EXPECT_EQ(gate.held(), 1u);
  EXPECT_TRUE(gate.Deal(0, Work{{0, "actor-0", "actor"}}).empty());  // nothing twice
}

TEST(FrameGateTest, AFrameIsTakenOnlyOfASlotItsActorWasDealt) {
  FrameGate<int> gate;
  // a frame before the request that deals its slot: held until it
  EXPECT_EQ(gate.Offer(StateId(0, 0, 4), "actor-0", "actor", 4), std::nullopt);
  EXPECT_EQ(gate.Deal(0, Work{{0, "actor-0", "actor"}, {1, "actor-1", "actor-host3"}}),
            (std::vector<int>{4}));
  // actor-1's key sending frames of slot 0, dealt to actor-0 only: held, never taken
  EXPECT_EQ(gate.Offer(StateId(0, 0, 4), "actor-1", "actor-host3", 66), std::nullopt);
  EXPECT_EQ(gate.Offer(StateId(0, 1, 0), "actor-1", "actor-host3", 10), std::optional<int>(10));
  // the round asked again, slot 0 to actor-1 as well (a copy on probation, or actor-0 lost):
  // its frame of slot 0 is its own now
  EXPECT_EQ(gate.Deal(0, Work{{0, "actor-1", "actor-host3"}}), (std::vector<int>{66}));
  EXPECT_EQ(gate.Offer(StateId(0, 0, 5), "actor-0", "actor", 5), std::optional<int>(5));
  // a frame of a slot of round 1 no request dealt it: held, and dropped once round 3 is asked
  EXPECT_EQ(gate.Offer(StateId(1, 2, 0), "actor-1", "actor-host3", 77), std::nullopt);
  EXPECT_TRUE(gate.Deal(1, Work{{2, "actor-0", "actor"}}).empty());
  EXPECT_EQ(gate.held(), 1u);
  EXPECT_TRUE(gate.Deal(3, Work{{0, "actor-0", "actor"}}).empty());
  EXPECT_EQ(gate.held(), 0u);
  EXPECT_EQ(gate.refused(), 1u);
  // and a frame of a round forgotten is refused at once
  EXPECT_EQ(gate.Offer(StateId(1, 2, 1), "actor-0", "actor", 1), std::nullopt);
  EXPECT_EQ(gate.refused(), 2u);
  EXPECT_EQ(gate.foreign(), 2u);
  EXPECT_EQ(gate.impersonations(), 0u);
  EXPECT_EQ(gate.held(), 0u);
}

TEST(FrameGateTest, AtMostKMaxHeldFramesAreHeldForEachIdentity) {
  FrameGate<int> gate;
  for (uint64_t s = 0; s < FrameGate<int>::kMaxHeld + 10; ++s) {
    EXPECT_EQ(gate.Offer(s, "actor-x", "actor-host3", 1), std::nullopt);
  }
  EXPECT_EQ(gate.held(), FrameGate<int>::kMaxHeld);
  EXPECT_EQ(gate.refused(), 10u);
  // another identity's frames are still held for it, and taken once its actor may send them
  EXPECT_EQ(gate.Offer(3, "actor-0", "actor", 3), std::nullopt);
  EXPECT_EQ(gate.Deal(0, Work{{0, "actor-0", "actor"}}), (std::vector<int>{3}));
  EXPECT_EQ(gate.held(), FrameGate<int>::kMaxHeld);
}

}  // namespace
}  // namespace clrvis
