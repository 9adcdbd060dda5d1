// Conversions between the two networks that travel between nodes and their DDS messages:
// PolicySnapshot <-> PolicyWeights (learner -> actors, with the rollout order: which actor
// steps which slot from which state, core/rollout_slot.h)
// and RewardNetWeights <-> RewardModelWeights (learner -> embedder). FromMessage parses the
// activation's name and validates (PolicySnapshot::Validate, RewardNetWeights::Validate): what
// does not pass is rejected, never applied.
#pragma once

#include <cstdint>

#include "core/nn/policy_snapshot.h"
#include "core/nn/reward_net.h"
#include "core/rollout_slot.h"
#include "idl/clrvis.h"

namespace clrvis {

msg::PolicyWeights ToMessage(const PolicySnapshot& snapshot, const RolloutOrder& rollout = {});
StatusOr<PolicySnapshot> FromMessage(const msg::PolicyWeights& message);
RolloutOrder RolloutOf(const msg::PolicyWeights& message);

msg::RewardModelWeights ToMessage(const RewardNetWeights& weights);
StatusOr<RewardNetWeights> FromMessage(const msg::RewardModelWeights& message);

}  // namespace clrvis
