// LoopOutputs: what the learner's loop (learner/clrvis_loop.h) tells the rest of the run: the
// policy with its rollout order, the reward model, the round's state requests. The node sends
// them over DDS (learner/learner_node.cc); tests record them.
#pragma once

#include "core/nn/policy_snapshot.h"
#include "core/nn/reward_net.h"
#include "core/rollout_slot.h"
#include "core/sampling.h"
#include "core/status.h"

namespace clrvis {

class LoopOutputs {
 public:
  virtual ~LoopOutputs() = default;
  virtual Status PublishPolicy(const PolicySnapshot& policy, const RolloutOrder& rollout) = 0;
  virtual Status PublishRewardModel(const RewardNetWeights& weights) = 0;
  virtual Status RequestStates(const SampleRequest& request) = 0;
};

}  // namespace clrvis
