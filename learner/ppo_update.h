// PpoUpdater: the optimisation phase of PPO on one rollout, as CleanRL: n_epochs passes over a
// fresh permutation, minibatches of batch_size, global gradient-norm clipping, one Adam step
// per minibatch, optional early stop past target_kl, learning rate annealed per update.
// Owns the Adam state (checkpointed) and the workspaces; not thread-safe.
#pragma once

#include <random>

#include "core/nn/optim.h"
#include "learner/ppo_config.h"
#include "learner/ppo_loss.h"
#include "learner/rollout.h"

namespace clrvis {

struct UpdateStats {
  double learning_rate = 0;
  double pg_loss = 0, v_loss = 0, entropy = 0;  // means over minibatches
  double approx_kl = 0;                         // of the last minibatch (CleanRL)
  double clip_fraction = 0;                     // mean over minibatches
  double grad_norm = 0;                         // mean, before clipping
  double explained_variance = 0;
  int epochs = 0;
};

class PpoUpdater {
 public:
  PpoUpdater(const ActorCritic<float>* agent, const PpoConfig& config, int64_t num_updates);

  // Runs update number `update` (1-based) on `buffer` (advantages computed) in place on params.
  UpdateStats Update(int64_t update, const RolloutBuffer& buffer, std::mt19937_64* rng,
                     float* params);

  nn::Adam<float>& adam() { return adam_; }

 private:
  void Gather(const RolloutBuffer& buffer, const std::vector<int>& order, int start);

  const ActorCritic<float>* agent_;
  PpoConfig config_;
  int64_t num_updates_;
  nn::Adam<float> adam_;
  PpoLoss<float> loss_;
  Minibatch<float> mb_;
  nn::VecX<float> grad_;
  std::vector<int> order_;
};

}  // namespace clrvis
