// What one PPO update reports, whoever collected its rollout (PpoTrainer in one process,
// PpoLearner from actors): the update's statistics and the episodes that ended in its rollout,
// with their oracle return (the paper's measure; evaluation only) beside the return of the
// reward PPO trained on.
#pragma once

#include <cstdint>
#include <vector>

#include "learner/ppo_update.h"

namespace clrvis {

struct EpisodeRecord {
  int64_t global_step = 0;   // env steps (all envs) when the episode ended
  double oracle_return = 0;  // sum of the paper's reward over the episode
  double train_return = 0;   // sum of the RewardSource's reward (equal for the oracle)
  int length = 0;
};

struct UpdateLog {
  int64_t update = 0;
  int64_t global_step = 0;
  double collect_seconds = 0, update_seconds = 0;
  UpdateStats stats;
  std::vector<EpisodeRecord> episodes;  // finished during this update's rollout
};

}  // namespace clrvis
