// RoundStates: the shares asked of each actor, what a quiet actor still owes (counted once),
// and frames kept by state id.
#include "learner/round_states.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

TEST(RoundStatesTest, AQuietActorOwesTheRestOfItsShareOnce) {
  RoundStates round;
  round.Asked({"a", "b", "c"}, 10, 100);  // shares 4, 3, 3
  EXPECT_EQ(round.requests(), 1);
  EXPECT_EQ(round.last_first_id(), 100u);
  for (uint64_t k = 0; k < 2; ++k) round.Add(200 + k, {{0.f}, 0.0, "b"});
  round.Add(300, {{0.f}, 0.0, "c"});
  const auto live = [](const std::string& actor) { return actor == "a"; };
  const auto quiet = round.MarkQuiet(live);
  ASSERT_EQ(quiet.size(), 2u);
  EXPECT_EQ(quiet[0].actor, "b");
  EXPECT_EQ(quiet[0].sent, 2);
  EXPECT_EQ(quiet[0].share, 3);
  EXPECT_EQ(quiet[1].actor, "c");
  EXPECT_EQ(round.owed(), 1 + 2);
  EXPECT_TRUE(round.MarkQuiet(live).empty());  // counted once
  EXPECT_EQ(round.TakeOwed(), 3);
  EXPECT_EQ(round.owed(), 0);
  // "a" itself sent nothing yet but is live: it owes nothing
  round.Asked({"a"}, 3, 200);
  EXPECT_EQ(round.requests(), 2);
  EXPECT_TRUE(round.MarkQuiet(live).empty());
}

TEST(RoundStatesTest, FramesAreKeptByIdAndSurviveANewRequest) {
  RoundStates round;
  round.Add(9, {{1.f}, 0.5, "a"});
  round.Add(3, {{2.f}, 0.25, "a"});
  round.Add(9, {{3.f}, 0.75, "a"});  // repeated: the last one counts
  round.ClearRequests();             // the round's first request after its frames (a replay)
  EXPECT_EQ(round.size(), 2u);
  EXPECT_TRUE(round.Has(3));
  EXPECT_EQ(round.frames().begin()->first, 3u);  // in id order
  EXPECT_EQ(round.frames().at(9).state[0], 3.f);
  round.Clear();
  EXPECT_EQ(round.size(), 0u);
  EXPECT_EQ(round.requests(), 0);
}

}  // namespace
}  // namespace clrvis
