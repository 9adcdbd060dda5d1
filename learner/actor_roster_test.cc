// ActorRoster: who is live by the time they were last heard, in id order whatever order they
// were heard in; a wait for the run's actors that ends in an error saying who is missing.
#include "learner/actor_roster.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

TEST(ActorRosterTest, LiveActorsInIdOrder) {
  ActorRoster roster(3.0);
  roster.Heard("actor-2", 10.0);
  roster.Heard("actor-0", 11.0);
  roster.Heard("actor-1", 12.0);
  roster.Heard("", 12.0);  // no id: ignored
  roster.Heard(std::string(129, 'x'), 12.0);
  EXPECT_EQ(roster.Live(12.0), (std::vector<std::string>{"actor-0", "actor-1", "actor-2"}));
  EXPECT_EQ(roster.Live(13.5), (std::vector<std::string>{"actor-0", "actor-1"}));
  EXPECT_FALSE(roster.IsLive("actor-2", 13.5));
  EXPECT_TRUE(roster.IsLive("actor-2", 13.0));  // exactly the timeout: still live
  roster.Heard("actor-2", 14.0);                // heard again
  EXPECT_TRUE(roster.IsLive("actor-2", 14.0));
  EXPECT_FALSE(roster.IsLive("nobody", 14.0));
}

TEST(ActorRosterTest, WaitingForTheRunsActorsEndsInAnErrorNamingTheLiveOnes) {
  ActorRoster roster(3.0);
  roster.Heard("actor-1", 1.0);
  EXPECT_FALSE(*roster.AllHere(3, 1.0, 1.0, 60.0));  // still waiting
  const auto late = roster.AllHere(3, 2.0, 61.0, 60.0);
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.status().code(), StatusCode::kDeadlineExceeded);
  EXPECT_NE(late.status().message().find("has 3 actors"), std::string::npos);
  EXPECT_NE(late.status().message().find("2 are missing; live: actor-1"), std::string::npos)
      << late.status().message();
  roster.Heard("actor-0", 2.0);
  roster.Heard("actor-2", 2.0);
  EXPECT_TRUE(*roster.AllHere(3, 2.0, 61.0, 60.0));
}

// A suspect (it sat on its work) is dealt nothing of its own while a trusted actor is live,
// only a copy on probation; when all live actors are suspect they do the work; a delivery
// trusts it again.
TEST(ActorRosterTest, SuspectsAreDealtOnlyCopiesUntilTheyDeliver) {
  ActorRoster roster(3.0);
  for (const char* id : {"actor-0", "actor-1", "actor-2"}) roster.Heard(id, 10.0);
  roster.Suspect("actor-0", 10.0);
  roster.Suspect("actor-0", 11.0);  // a suspect since the first time
  EXPECT_EQ(roster.suspects().at("actor-0"), 10.0);
  EXPECT_EQ(roster.Dealable(11.0), (std::vector<std::string>{"actor-1", "actor-2"}));
  EXPECT_EQ(roster.OnProbation(11.0), std::vector<std::string>{"actor-0"});
  roster.Suspect("actor-1", 11.0);
  roster.Suspect("actor-2", 11.0);
  EXPECT_EQ(roster.Dealable(11.0).size(), 3u);  // all suspect: the work has to go somewhere
  EXPECT_TRUE(roster.OnProbation(11.0).empty());
  roster.Delivered("actor-1");
  EXPECT_FALSE(roster.IsSuspect("actor-1"));
  EXPECT_EQ(roster.Dealable(11.0), std::vector<std::string>{"actor-1"});
  // a suspect that is not live is neither dealt nor on probation
  EXPECT_EQ(roster.OnProbation(13.5), (std::vector<std::string>{}));
}

}  // namespace
}  // namespace clrvis
