// LoadCheckpointPolicy: the policy in a run's learner.ckpt at a round's end is the one the next
// round's states are sampled with (the parameters after the round's last update); another
// run's shape is refused.
#include "learner/checkpoint_policy.h"

#include "learner/clrvis_loop_test_fixture.h"

namespace clrvis {
namespace {

class CheckpointPolicyTest : public ClrvisLoopTest {};

TEST_F(CheckpointPolicyTest, TheCheckpointsPolicyIsTheLastOnePublished) {
  auto loop = Make();
  GiveFeedback(loop.get());
  Train(loop.get(), 2);  // the round ends: a checkpoint
  ASSERT_EQ(loop->round(), 1);
  Hear(loop.get(), {"actor-0"});
  Tick(loop.get());  // round 1's states are sampled with the policy the round ended with
  auto policy = LoadCheckpointPolicy(options_, options_.run_dir + "/learner.ckpt");
  ASSERT_TRUE(policy.ok()) << policy.status().message();
  EXPECT_EQ(policy->env, "reacher");
  EXPECT_EQ(policy->params, out_.policies.back().params);
  EXPECT_NE(policy->params, out_.policies.front().params);  // trained since the first
  LoopOptions other = options_;
  other.ppo.hidden = {5};
  EXPECT_FALSE(LoadCheckpointPolicy(other, options_.run_dir + "/learner.ckpt").ok());
  EXPECT_FALSE(LoadCheckpointPolicy(options_, options_.run_dir + "/none.ckpt").ok());
}

}  // namespace
}  // namespace clrvis
