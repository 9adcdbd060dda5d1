// The optimisation state of PPO that a checkpoint holds whoever collects the rollouts (the
// single-process PpoTrainer, the distributed PpoLearner): parameters, Adam, and the observation
// and return statistics. Read() fills a PpoState without touching the live objects, so a bad
// file changes nothing; Apply() then installs it.
#pragma once

#include <vector>

#include "core/binary_io.h"
#include "core/nn/mlp.h"
#include "core/nn/optim.h"
#include "core/nn/policy_snapshot.h"
#include "core/nn/running_stats.h"
#include "learner/actor_critic.h"
#include "learner/ppo_config.h"

namespace clrvis {

struct PpoState {
  std::vector<float> params;
  nn::VecX<float> adam_m, adam_v;
  int64_t adam_step = 0;
  RunningMeanStd obs, returns;

  static void Write(BinaryWriter* w, const nn::VecX<float>& params, nn::Adam<float>& adam,
                    const ObsNormalizer& obs, const RewardScaler& rewards);
  // Reads into this state sized for `params` parameters and obs_dim observations.
  void Read(BinaryReader* r, size_t params, int obs_dim);
  void Apply(nn::VecX<float>* params, nn::Adam<float>* adam, ObsNormalizer* obs,
             RewardScaler* rewards) const;
};

// The policy half of an actor-critic with the statistics it normalises with, as actors get it.
PolicySnapshot MakePolicySnapshot(uint64_t version, const std::string& env,
                                  const ActorCritic<float>& agent, const PpoConfig& ppo,
                                  const ObsNormalizer& obs, const float* params);

}  // namespace clrvis
