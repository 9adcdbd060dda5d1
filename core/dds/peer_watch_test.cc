// PeerWatch and the roles it waits for: each node role meets the others it shares a topic with
// (NodeStatus aside); the watch stalls only past its deadline with a role not met (never met,
// or lost and not met again), names the missing roles, never with a deadline of 0; a replayer
// stands in for every role; a role is met only when every topic it shares with the node has an
// endpoint matched with one of its participants.
#include "core/dds/peer_watch.h"

#include <gtest/gtest.h>

#include <map>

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
  EXPECT_NE(
      s.message().find("shared with embedder matched an endpoint of its participants for 60 s"),
      std::string::npos)
      << s.message();
  EXPECT_FALSE(IsDiscoveryStall(Unavailable("another thing")));
}

// A stall's message says, for each role not met, what the watch's describer tells of it (the
// node's: how many of its participants were discovered, which shared topics matched nothing).
TEST(PeerWatchTest, AStallSaysWhatItKnowsOfEachRoleNotMet) {
  ManualClock clock;
  PeerWatch watch(
      {"learner", "embedder"}, 20, &clock, [] { return Roles{"learner"}; }, 0, nullptr,
      [](const std::string& role) { return role == "embedder" ? "none discovered" : "?"; });
  EXPECT_TRUE(watch.Check().ok());
  clock.Advance(21);
  const Status s = watch.Check();
  ASSERT_TRUE(IsDiscoveryStall(s));
  EXPECT_NE(s.message().find("for 20 s (dds.discovery_deadline_s) (embedder: none discovered)"),
            std::string::npos)
      << s.message();
  EXPECT_EQ(s.message().find("learner: ?"), std::string::npos) << s.message();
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

// A node that starts again with a new participant gives it longer each time (a lossy link can
// need more than the deadline to meet every role), at most 8x; 0 stays 0 (never).
TEST(PeerWatchTest, EachNewParticipantIsGivenTwiceTheDeadlineOfTheLast) {
  EXPECT_EQ(DeadlineAfter(20, 0), 20);
  EXPECT_EQ(DeadlineAfter(20, 1), 40);
  EXPECT_EQ(DeadlineAfter(20, 2), 80);
  EXPECT_EQ(DeadlineAfter(20, 3), 160);
  EXPECT_EQ(DeadlineAfter(20, 9), 160);
  EXPECT_EQ(DeadlineAfter(0, 5), 0);
}

// After restarts the longer deadline is for a role none of whose participants was discovered;
// a role discovered whose endpoints did not all match gets the first deadline again, however
// many new participants it took (Fast DDS 2.9.1 loses an endpoint's match now and then).
TEST(PeerWatchTest, ARoleDiscoveredButNotMatchedGetsTheFirstDeadlineAfterRestarts) {
  ManualClock clock;
  PeerWatch::Seen seen;
  PeerWatch watch(
      {"learner", "embedder"}, 20, &clock, [] { return Roles{"learner"}; },
      /*restarts=*/2, [&](const std::string&) { return seen; });
  EXPECT_TRUE(watch.Check().ok());
  EXPECT_EQ(watch.Deadline(), 80);  // nothing of the embedder's heard: 20 s doubled twice
  clock.Advance(21);
  EXPECT_TRUE(watch.Check().ok());
  seen.participants = 1;  // its participant was discovered, an endpoint of it never matched
  clock.Advance(0.5);
  const Status s = watch.Check();
  EXPECT_EQ(watch.Deadline(), 20);
  ASSERT_TRUE(IsDiscoveryStall(s));
  EXPECT_NE(s.message().find("for 20 s"), std::string::npos) << s.message();
}

// Of the two ends of a stalled pair only one gives up at the deadline (the greater GUID
// prefix): the other waits half as long again and meets the new participant instead.
TEST(PeerWatchTest, OfAStalledPairThePeerThatGivesUpFirstIsWaitedFor) {
  ManualClock clock;
  const PeerWatch::Seen seen{1, /*peer_restarts_first=*/true};
  PeerWatch watch(
      {"embedder"}, 20, &clock, [] { return Roles{}; }, 0,
      [&](const std::string&) { return seen; });
  EXPECT_TRUE(watch.Check().ok());
  EXPECT_EQ(watch.Deadline(), 30);
  clock.Advance(25);
  EXPECT_TRUE(watch.Check().ok());
  clock.Advance(5.5);
  EXPECT_TRUE(IsDiscoveryStall(watch.Check()));  // it did not: this end goes after all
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

// A secure pair of endpoints matches on its own after the participants' handshake (each pair's
// crypto tokens): one topic matched with a role is not the role met. Seen in a 16-actor run: the
// labeler and the learner each matched the other on some topic while the round's ranking never
// reached the learner, which asked the round again only at its 300 s feedback deadline.
TEST(PeerWatchTest, ARoleIsMetOnlyOnEveryTopicItSharesWithTheNode) {
  const std::string ranking = TopicTraits<msg::ClusterRanking>::kName;
  const std::string comparisons = TopicTraits<msg::Comparisons>::kName;
  const std::string frames = TopicTraits<msg::LabelFrame>::kName;
  const std::string map = TopicTraits<msg::StateMap>::kName;
  const std::string requests = TopicTraits<msg::SampleRequest>::kName;
  const std::string status = TopicTraits<msg::NodeStatus>::kName;
  const std::string reward = TopicTraits<msg::RewardModelWeights>::kName;
  EXPECT_EQ(SharedTopics("labeler", "learner"), (Roles{reward, requests, ranking, comparisons}));
  EXPECT_EQ(SharedTopics("labeler", "embedder"), (Roles{map}));
  // the labeler's frame gate takes the learner's word for an actor's certificate
  // (core/frame_gate.h), not the actors' statuses; the learner's roster works from them
  EXPECT_EQ(SharedTopics("labeler", "actor"), (Roles{frames}));
  EXPECT_EQ(SharedTopics("actor", "labeler"), (Roles{frames}));
  const std::string chunks = TopicTraits<msg::RolloutChunk>::kName;
  const std::string policy = TopicTraits<msg::PolicyWeights>::kName;
  EXPECT_EQ(SharedTopics("learner", "actor"), (Roles{policy, chunks, requests, frames, status}));
  EXPECT_EQ(SharedTopics("actor", "learner"), SharedTopics("learner", "actor"));
  EXPECT_TRUE(SharedTopics("labeler", "launcher").empty());  // NodeStatus alone
  // the labeler's topics: its ranking writer matched the learner, its comparisons writer not
  std::map<std::string, Roles> on = {
      {requests, {"learner"}}, {reward, {"learner"}}, {ranking, {"learner", "recorder"}},
      {map, {"embedder"}},     {frames, {"actor"}},   {status, {"actor", "launcher"}}};
  const auto matched_on = [&on](const std::string& t) { return on[t]; };
  EXPECT_EQ(RolesMetOnEveryTopic("labeler", matched_on, {"learner", "embedder", "actor"}),
            (Roles{"embedder", "actor"}));
  on[comparisons] = {"learner"};
  EXPECT_EQ(RolesMetOnEveryTopic("labeler", matched_on, {"learner", "embedder", "actor"}),
            (Roles{"learner", "embedder", "actor"}));
  // the actors' statuses matched but not their frames: the actors are not met
  on[frames] = {};
  EXPECT_EQ(RolesMetOnEveryTopic("labeler", matched_on, {"learner", "embedder", "actor"}),
            (Roles{"learner", "embedder"}));
  // a replayer matched anywhere stands in for every role (it speaks for those it recorded)
  EXPECT_EQ(
      RolesMetOnEveryTopic("labeler", [](const std::string&) { return Roles{}; }, {"replayer"}),
      (Roles{"replayer"}));
}

// A recorder meets the node roles that publish a topic it records, each on every such topic.
TEST(PeerWatchTest, ARecorderMeetsThePublishersOfItsTopicsOnEachOfThem) {
  const std::string weights = TopicTraits<msg::PolicyWeights>::kName;
  const std::string frames = TopicTraits<msg::LabelFrame>::kName;
  const std::string chunks = TopicTraits<msg::RolloutChunk>::kName;
  const std::string status = TopicTraits<msg::NodeStatus>::kName;
  EXPECT_EQ(NodePublishersOf({weights}), Roles{"learner"});
  EXPECT_EQ(NodePublishersOf({frames, weights}), (Roles{"learner", "actor"}));
  EXPECT_EQ(NodePublishersOf({status}), (Roles{"learner", "embedder", "labeler", "actor"}));
  EXPECT_TRUE(NodePublishersOf({}).empty());
  std::map<std::string, Roles> on = {{weights, {"learner"}}, {frames, {"actor"}}, {chunks, {}}};
  const auto matched_on = [&on](const std::string& t) { return on[t]; };
  EXPECT_EQ(PublishersMetOnTopics({weights, frames}, matched_on, {}), (Roles{"learner", "actor"}));
  // the actors' frames matched, their chunks not: the actors are not met
  EXPECT_EQ(PublishersMetOnTopics({weights, frames, chunks}, matched_on, {}), Roles{"learner"});
  EXPECT_EQ(
      PublishersMetOnTopics({chunks}, [](const std::string&) { return Roles{}; }, {"replayer"}),
      (Roles{"replayer"}));
}

}  // namespace
}  // namespace clrvis::dds
