// RolloutChunk: filled in place without reallocating, and validated the way the learner takes
// chunks (shape, sizes, finite values, actor id, the slot state it ends in).
#include "core/rollout_chunk.h"

#include <gtest/gtest.h>

#include <cmath>

namespace clrvis {
namespace {

RolloutChunk Filled(int steps) {
  RolloutChunk c;
  c.actor_id = "actor-0";
  c.Reserve(8, 3, 2);
  const double obs[3] = {1, 2, 3}, next[3] = {4, 5, 6}, action[2] = {0.5, -0.5};
  for (int t = 0; t < steps; ++t) c.Append(obs, next, action, -1.25, false, t == steps - 1, 0.75);
  c.slot = 2;
  c.first_step = 100;
  c.end = FreshSlot(2);
  c.end.steps = 100 + static_cast<uint64_t>(steps);
  c.end.started = true;
  c.end.physics = {0.5, 1.5};
  return c;
}

TEST(RolloutChunkTest, AppendFillsEveryRowInPlace) {
  RolloutChunk c = Filled(8);
  const float* storage = c.obs.data();
  EXPECT_EQ(c.steps, 8);
  EXPECT_EQ(c.obs.size(), 24u);
  EXPECT_EQ(c.next_obs[3], 4.f);
  EXPECT_EQ(c.actions[1], -0.5f);
  EXPECT_EQ(c.log_probs[7], -1.25f);
  EXPECT_EQ(c.truncated[7], 1);
  EXPECT_EQ(c.truncated[6], 0);
  EXPECT_EQ(c.oracle_rewards[0], 0.75f);
  EXPECT_TRUE(c.Validate(3, 2).ok());
  c.Clear();
  EXPECT_EQ(c.steps, 0);
  const double obs[3] = {0, 0, 0};
  c.Append(obs, obs, obs, 0, false, false, 0);
  EXPECT_EQ(c.obs.data(), storage);  // the capacity stayed
}

TEST(RolloutChunkTest, ValidateRefusesWhatTheLearnerMustNotTake) {
  const RolloutChunk good = Filled(4);
  EXPECT_NE(good.Validate(11, 2).message().find("obs/act 3/2"), std::string::npos);
  RolloutChunk c = good;
  c.log_probs.pop_back();
  EXPECT_NE(c.Validate(3, 2).message().find("sizes"), std::string::npos);
  c = good;
  c.steps = 0;
  c.obs.clear();
  EXPECT_FALSE(c.Validate(3, 2).ok());
  c = good;
  c.next_obs[2] = NAN;
  EXPECT_NE(c.Validate(3, 2).message().find("non-finite"), std::string::npos);
  c = good;
  c.actor_id.clear();
  EXPECT_FALSE(c.Validate(3, 2).ok());
  c.actor_id = std::string(129, 'a');
  EXPECT_FALSE(c.Validate(3, 2).ok());
  // the end state: of its slot, its steps on, started, finite
  for (int k = 0; k < 4; ++k) {
    c = good;
    if (k == 0) c.end.slot = 3;
    if (k == 1) c.end.steps += 1;
    if (k == 2) c.end.started = false;
    if (k == 3) c.end.physics[1] = INFINITY;
    EXPECT_FALSE(c.Validate(3, 2).ok()) << k;
  }
}

}  // namespace
}  // namespace clrvis
