// RoundStates: a round's states by sample slot (shares, which are complete), frames kept by
// state id whatever order they came in, ids that are not the round's refused.
#include "learner/round_states.h"

#include <gtest/gtest.h>

#include "core/sampling.h"

namespace clrvis {
namespace {

RoundStates::Frame FrameBy(const std::string& actor, float x = 0.f) { return {{x}, 0.0, actor}; }

TEST(RoundStatesTest, SlotsTheirSharesAndWhichAreComplete) {
  RoundStates round;
  round.Begin(2, 3, 10);  // shares 4, 3, 3
  EXPECT_EQ(round.slots(), 3);
  EXPECT_EQ(round.share(0), 4);
  EXPECT_EQ(round.share(2), 3);
  for (uint32_t j = 0; j < 4; ++j) EXPECT_TRUE(round.Add(StateId(2, 0, j), FrameBy("a")));
  for (uint32_t j = 0; j < 2; ++j) EXPECT_TRUE(round.Add(StateId(2, 1, j), FrameBy("b")));
  EXPECT_TRUE(round.complete(0));
  EXPECT_FALSE(round.complete(1));
  EXPECT_EQ(round.received(1), 2);
  EXPECT_FALSE(round.AllComplete());
  for (uint32_t j = 0; j < 3; ++j) round.Add(StateId(2, 1, j), FrameBy("a"));
  for (uint32_t j = 0; j < 3; ++j) round.Add(StateId(2, 2, j), FrameBy("a"));
  EXPECT_TRUE(round.AllComplete());
  EXPECT_EQ(round.size(), 10u);
}

TEST(RoundStatesTest, FramesAreKeptByIdAndOnlyTheRoundsAreTaken) {
  RoundStates round;
  round.Begin(1, 2, 4);  // slots of 2 states
  EXPECT_TRUE(round.Add(StateId(1, 1, 0), FrameBy("a", 1.f)));
  EXPECT_TRUE(round.Add(StateId(1, 0, 1), FrameBy("a", 2.f)));
  EXPECT_TRUE(round.Add(StateId(1, 1, 0), FrameBy("b", 3.f)));  // repeated: the first counts
  EXPECT_EQ(round.received(1), 1);
  EXPECT_EQ(round.frames().at(StateId(1, 1, 0)).state[0], 1.f);
  EXPECT_FALSE(round.Add(StateId(1, 1, 2), FrameBy("a")));  // past the slot's share
  EXPECT_FALSE(round.Add(StateId(1, 2, 0), FrameBy("a")));  // a slot the round does not have
  EXPECT_FALSE(round.Add(StateId(0, 0, 0), FrameBy("a")));  // another round's
  EXPECT_EQ(round.size(), 2u);
  EXPECT_EQ(round.frames().begin()->first, StateId(1, 0, 1));  // in id order
  // asked again (a replay's frames came first), the round keeps its frames
  round.Begin(1, 2, 4);
  EXPECT_EQ(round.size(), 2u);
  EXPECT_EQ(round.received(0), 1);
  // a new round forgets the last one's
  round.Begin(2, 2, 4);
  EXPECT_EQ(round.size(), 0u);
  round.Clear();
  EXPECT_EQ(round.requests(), 0);
}

}  // namespace
}  // namespace clrvis
