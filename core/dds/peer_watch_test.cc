// PeerWatch and the roles it waits for: each node role meets the others it shares a topic with
// (NodeStatus aside); the watch stalls only past its deadline with a role not met (never met,
// or lost and not met again), names the missing roles, never with a deadline of 0; a replayer
// stands in for every role.
#include "core/dds/peer_watch.h"

#include <gtest/gtest.h>

#include "core/dds/roles.h"
#include "core/dds/topics.h"

namespace clrvis::dds {
namespace {

using Roles = std::vector<std::string>;

TEST(PeerWatchTest, EachNodeWaitsForTheRolesItSharesATopicWith) {
  EXPECT_EQ(PeersOf("learner"), (Roles{"embedder", "labeler", "actor"}));
  EXPECT_EQ(PeersOf("embedder"), (Roles{"learner", "labeler", "actor"}));
  EXPECT_EQ(PeersOf("labeler"), (Roles{"learner", "embedder", "actor"}));
  EXPECT_EQ(PeersOf("actor"), (Roles{"learner", "embedder", "labeler"}));
  EXPECT_TRUE(PeersOf("recorder").empty());  // no node waits for a recorder, nor it for them
  EXPECT_TRUE(PeersOf("nobody").empty());
  EXPECT_EQ(NodeReadersOf(TopicTraits<msg::LabelFrame>::kName),
            (Roles{"learner", "embedder", "labeler"}));
}

TEST(PeerWatchTest, StallsPastItsDeadlineNamingTheRolesNotMet) {
  ManualClock clock;
  Roles matched = {"learner"};
  PeerWatch watch({"learner", "embedder", "labeler"}, 60, &clock, [&] { return matched; });
  EXPECT_TRUE(watch.Check().ok());
  EXPECT_EQ(watch.missing(), (Roles{"embedder", "labeler"}));
  clock.Advance(30);
  EXPECT_EQ(watch.Waiting(), "waiting 30 s for its embedder, labeler to match");
  matched = {"learner", "labeler"};
  EXPECT_TRUE(watch.Check().ok());
  EXPECT_EQ(watch.missing(), Roles{"embedder"});
  clock.Advance(31);
  const Status s = watch.Check();
  EXPECT_EQ(s.code(), StatusCode::kUnavailable);
  EXPECT_TRUE(IsDiscoveryStall(s));
  EXPECT_TRUE(watch.stalled());
  EXPECT_NE(s.message().find("participant of embedder for 60 s"), std::string::npos) << s.message();
  EXPECT_FALSE(IsDiscoveryStall(Unavailable("another thing")));
}

// A role met and then lost (its node died; its successor's handshake with this participant
// stalled) stalls the watch a deadline after it was last matched, not before.
TEST(PeerWatchTest, ARoleLostIsGivenTheDeadlineToBeMetAgain) {
  ManualClock clock;
  Roles matched = {"learner", "actor"};
  PeerWatch watch({"learner", "actor"}, 5, &clock, [&] { return matched; });
  EXPECT_TRUE(watch.Check().ok());
  EXPECT_TRUE(watch.all_met());
  EXPECT_EQ(watch.Waiting(), "");
  clock.Advance(100);
  EXPECT_TRUE(watch.Check().ok());  // still matched: it was met just now
  matched = {"actor"};              // the learner died
  clock.Advance(4);
  EXPECT_TRUE(watch.Check().ok());
  EXPECT_NEAR(watch.waited_s(), 4, 1e-9);
  matched = {"learner", "actor"};  // its successor matched in time
  clock.Advance(0.5);
  EXPECT_TRUE(watch.Check().ok());
  matched = {"actor"};
  clock.Advance(5.5);
  EXPECT_TRUE(IsDiscoveryStall(watch.Check()));  // and this one never came back
}

TEST(PeerWatchTest, NeverFiresWithoutADeadlineAndAReplayerIsEveryRole) {
  ManualClock clock;
  PeerWatch patient({"learner"}, 0, &clock, [] { return Roles{}; });
  clock.Advance(1e6);
  EXPECT_TRUE(patient.Check().ok());
  EXPECT_FALSE(patient.all_met());
  PeerWatch replayed({"learner", "embedder"}, 5, &clock, [] { return Roles{"replayer"}; });
  EXPECT_TRUE(replayed.Check().ok());
  EXPECT_TRUE(replayed.all_met());
}

}  // namespace
}  // namespace clrvis::dds
