// The learner's checkpoint (RUN/learner.ckpt): everything a resumed learner needs to go on as
// if it had never stopped: PPO (weights, Adam, normalisers, RNG), the reward model (each
// member's weights, Adam and input statistics, and its fitter: whether it has fitted, its
// minibatch stream) and the loop's position (LoopPosition). Written atomically (a crash leaves the
// last one whole); the comparison dataset is its own durable log beside it. A file that is not a
// checkpoint of this format, or of another run's shape, is refused with the reason.
//
// It holds what the run computed and nothing of how its sessions went (no clock, no count of
// publications): a run resumed from it ends with the same checkpoint, byte for byte, as one
// that never stopped.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "learner/ppo_learner.h"
#include "learner/reward_ensemble.h"
#include "learner/reward_learning.h"
#include "learner/reward_model.h"

namespace clrvis {

// Where Algorithm 1 is: gathering a round's feedback, training PPO after it, or finished.
enum class LoopPhase : uint8_t { kFeedback = 0, kTraining = 1, kDone = 2 };
const char* LoopPhaseName(LoopPhase phase);  // "feedback", "training", "done"

struct LoopPosition {
  LoopPhase phase = LoopPhase::kFeedback;
  int round = 0;
  int64_t steps_in_phase = 0;          // PPO env steps since the round's feedback
  uint64_t reward_version = 0;         // the last RewardModelWeights version published
  std::vector<double> recent_returns;  // the oracle returns metrics.csv averages
  // the round's reward model against the oracle, after its fit and before (metrics.csv)
  RewardAgreement fit_agreement, heldout_agreement;
  uint64_t curve_rows = 0, metrics_rows = 0;  // rows of the logs at the checkpoint
};

// The parts the learner owns; the checkpoint reads and writes them through their own
// SaveTo / LoadFrom.
struct LearnerState {
  PpoLearner* ppo;
  RewardEnsemble* reward;
  LoopPosition* position;
};

Status SaveLearnerCheckpoint(const std::string& path, const LearnerState& state);
// `rounds` is the run's: a position outside it is refused.
Status LoadLearnerCheckpoint(const std::string& path, int rounds, const LearnerState& state);

}  // namespace clrvis
