// ActorIdentities: an actor id belongs to the certificate that announced it first; work and
// statuses of it under another are refused and counted; without DDS Security nothing is bound.
#include "core/actor_identities.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

TEST(ActorIdentitiesTest, AnIdIsItsFirstAnnouncersForTheRun) {
  ActorIdentities ids;
  EXPECT_FALSE(ids.Speaks("actor-0", "actor-host1"));  // not announced yet
  EXPECT_TRUE(ids.Claim("actor-0", "actor-host1"));
  EXPECT_TRUE(ids.Claim("actor-0", "actor-host1"));  // a restarted actor, same certificate
  EXPECT_TRUE(ids.Speaks("actor-0", "actor-host1"));
  EXPECT_FALSE(ids.Claim("actor-0", "actor-host2"));
  EXPECT_FALSE(ids.Speaks("actor-0", "actor-host2"));
  EXPECT_TRUE(ids.Claim("actor-1", "actor-host2"));
  EXPECT_EQ(ids.refused(), 3u);
}

TEST(ActorIdentitiesTest, WithoutDdsSecurityNothingIsBound) {
  ActorIdentities ids;
  EXPECT_TRUE(ids.Speaks("actor-0", ""));
  EXPECT_TRUE(ids.Claim("actor-0", ""));
  EXPECT_TRUE(ids.Claim("actor-0", "actor-host1"));  // the first certificate binds it
  EXPECT_EQ(ids.refused(), 0u);
}

TEST(ActorIdentitiesTest, AtMostSoManyIdsAreBound) {
  ActorIdentities ids;
  for (size_t i = 0; i < ActorIdentities::kMaxActors; ++i) {
    ASSERT_TRUE(ids.Claim("a" + std::to_string(i), "h"));
  }
  EXPECT_FALSE(ids.Claim("one-more", "h"));
  EXPECT_TRUE(ids.Claim("a0", "h"));
  EXPECT_EQ(ids.refused(), 1u);
}

}  // namespace
}  // namespace clrvis
