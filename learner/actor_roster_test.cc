// ActorRoster: who is live by the time they were last heard, in id order whatever order they
// were heard in, with their environments.
#include "learner/actor_roster.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

TEST(ActorRosterTest, LiveActorsInIdOrderWithTheirEnvs) {
  ActorRoster roster(3.0);
  roster.Heard("actor-2", 4, 10.0);
  roster.Heard("actor-0", 1, 11.0);
  roster.Heard("actor-1", 0, 12.0);  // at least one env
  roster.Heard("", 5, 12.0);         // no id: ignored
  roster.Heard(std::string(129, 'x'), 5, 12.0);
  int envs = 0;
  EXPECT_EQ(roster.Live(12.0, &envs), (std::vector<std::string>{"actor-0", "actor-1", "actor-2"}));
  EXPECT_EQ(envs, 6);
  EXPECT_EQ(roster.Live(13.5, &envs), (std::vector<std::string>{"actor-0", "actor-1"}));
  EXPECT_EQ(envs, 2);
  EXPECT_FALSE(roster.IsLive("actor-2", 13.5));
  EXPECT_TRUE(roster.IsLive("actor-2", 13.0));  // exactly the timeout: still live
  roster.Heard("actor-2", 1000, 14.0);          // heard again; envs clamped to 256
  EXPECT_TRUE(roster.IsLive("actor-2", 14.0));
  roster.Live(14.0, &envs);
  EXPECT_EQ(envs, 1 + 1 + 256);
  EXPECT_FALSE(roster.IsLive("nobody", 14.0));
}

}  // namespace
}  // namespace clrvis
