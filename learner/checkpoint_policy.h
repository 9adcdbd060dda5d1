// The policy a run's learner checkpoint (RUN/learner.ckpt) holds: its PPO actor and observation
// statistics, for showing what the trained agent does. The options must be the run's (the
// checkpoint's shapes are checked against them); nothing of the run is changed.
#pragma once

#include <string>

#include "core/nn/policy_snapshot.h"
#include "core/status.h"
#include "learner/clrvis_loop.h"

namespace clrvis {

StatusOr<PolicySnapshot> LoadCheckpointPolicy(const LoopOptions& options,
                                              const std::string& checkpoint);

}  // namespace clrvis
