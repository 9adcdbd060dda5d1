// A run's ids and the roles in its GUID prefixes, without a participant.
#include "core/dds/run_identity.h"

#include <gtest/gtest.h>

#include "core/dds/roles.h"

namespace clrvis::dds {
namespace {

TEST(RunIdentityTest, APrefixSaysItsRunAndRoleAndNothingElseDoes) {
  const RunId id = ParseRunId(NewRunId().value()).value();
  const RunId other = ParseRunId(NewRunId().value()).value();
  ASSERT_NE(id, other);
  for (const RoleTopics& role : Roles()) {
    const GuidPrefix a = PrefixOf(id, role.role).value();
    const GuidPrefix b = PrefixOf(id, role.role).value();
    EXPECT_NE(a, b) << "a restarted node is a new participant";
    EXPECT_EQ(RoleOf(id, a), role.role);
    EXPECT_EQ(RoleOf(other, a), std::nullopt);
  }
  GuidPrefix forged = PrefixOf(id, "actor").value();
  forged[7] = 0;  // no role
  EXPECT_EQ(RoleOf(id, forged), std::nullopt);
  forged[7] = 200;  // past the roles
  EXPECT_EQ(RoleOf(id, forged), std::nullopt);
  EXPECT_FALSE(PrefixOf(id, "stranger").ok());
}

TEST(RunIdentityTest, RunIdsAreFourteenHexDigits) {
  const std::string hex = NewRunId().value();
  EXPECT_EQ(hex.size(), 14u);
  EXPECT_TRUE(ParseRunId("00ff00FF00aa01").ok());
  for (const char* bad :
       {"", "00ff00ff00aa0", "00ff00ff00aa011", "00ff00ff00aa0g", "0x00ff00ff00aa"}) {
    EXPECT_FALSE(ParseRunId(bad).ok()) << bad;
  }
}

TEST(RunIdentityTest, EachControlTopicHasItsRightfulWriters) {
  EXPECT_TRUE(MayPublish("learner", "clrvis/PolicyWeights"));
  EXPECT_TRUE(MayPublish("replayer", "clrvis/PolicyWeights"));
  for (const char* role : {"actor", "embedder", "labeler", "launcher", "recorder"}) {
    EXPECT_FALSE(MayPublish(role, "clrvis/PolicyWeights")) << role;
    EXPECT_FALSE(MayPublish(role, "clrvis/SampleRequest")) << role;
  }
  EXPECT_TRUE(MayPublish("embedder", "clrvis/StateMap"));
  EXPECT_FALSE(MayPublish("learner", "clrvis/StateMap"));
  EXPECT_TRUE(MayPublish("labeler", "clrvis/ClusterRanking"));
  EXPECT_FALSE(MayPublish("actor", "clrvis/ClusterRanking"));
  EXPECT_TRUE(MayPublish("actor", "clrvis/LabelFrame"));
  EXPECT_FALSE(MayPublish("labeler", "clrvis/LabelFrame"));
  EXPECT_FALSE(MayPublish("nobody", "clrvis/NodeStatus"));
}

}  // namespace
}  // namespace clrvis::dds
