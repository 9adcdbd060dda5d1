// PpoTrainer: PPO in one process on n_envs environments, CleanRL's loop: collect n_steps per
// env with the current policy (observations normalised, rewards from a RewardSource scaled),
// GAE, then the PPO update. The oracle baseline and the tests run it directly; the learner node
// runs the same update on rollouts that arrive over DDS. The environments come from a factory
// (core/environment.h; `clrvis oracle` gives it MuJoCo's, actors/env.h).
//
// Logs every finished episode's oracle return (the paper's measure; evaluation only: the
// training reward comes from the RewardSource alone). Save()/Load() checkpoint everything that
// decides what happens next (weights, Adam, normalisers, every RNG, every env's physics), so a
// restored trainer continues bit for bit. Not thread-safe.
#pragma once

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/environment.h"
#include "core/nn/policy_snapshot.h"
#include "core/nn/running_stats.h"
#include "learner/actor_critic.h"
#include "learner/ppo_config.h"
#include "learner/ppo_update.h"
#include "learner/reward_source.h"
#include "learner/update_log.h"

namespace clrvis {

struct TrainerOptions {
  std::string env;  // the task (core/task_spec.h) the factory's environments are of
  uint64_t seed = 0;
  PpoConfig ppo;
  int64_t total_steps = 1000000;  // sets the number of updates (and the LR schedule)
};

class PpoTrainer {
 public:
  static StatusOr<std::unique_ptr<PpoTrainer>> Create(const TrainerOptions& options,
                                                      const EnvironmentFactory& make_env,
                                                      RewardSource* reward);

  // One rollout and one update.
  Status Iterate(UpdateLog* log);
  bool done() const { return update_ >= num_updates_; }

  Status Save(const std::string& path) const;
  Status Load(const std::string& path);

  // The current policy as actors receive it (PolicyWeights), tagged with `version`.
  PolicySnapshot Policy(uint64_t version) const;

  // The deterministic (mean) action of the current policy for a raw observation.
  void MeanAction(const double* raw_obs, double* action);

  int64_t update() const { return update_; }
  int64_t num_updates() const { return num_updates_; }
  int64_t global_step() const { return global_step_; }
  const nn::VecX<float>& params() const { return params_; }
  const ActorCritic<float>& agent() const { return agent_; }
  const ObsNormalizer& obs_normalizer() const { return obs_norm_; }
  const TrainerOptions& options() const { return options_; }
  Environment* env(int i) { return envs_[i].get(); }

 private:
  PpoTrainer(const TrainerOptions& options, const EnvironmentFactory& make_env,
             RewardSource* reward, const TaskSpec* spec, nn::Activation activation);
  Status Collect(UpdateLog* log);
  // normalises a raw observation (updating the statistics when `learn`) into column `col`
  void Observe(const double* raw, bool learn, nn::MatX<float>* out, int col);
  void Values(const nn::MatX<float>& obs, nn::VecX<float>* values);

  TrainerOptions options_;
  EnvironmentFactory make_env_;
  RewardSource* reward_;
  const TaskSpec* spec_;
  ActorCritic<float> agent_;
  // an Eigen vector, so its alignment, and with it Eigen's summation order, is the same in a
  // restored trainer as in the original: bit-for-bit resumption depends on it
  nn::VecX<float> params_;
  std::unique_ptr<PpoUpdater> updater_;
  std::vector<std::unique_ptr<Environment>> envs_;
  ObsNormalizer obs_norm_;
  RewardScaler reward_scaler_;
  std::mt19937_64 rng_;
  RolloutBuffer buffer_;
  int64_t num_updates_ = 0, update_ = 0;
  int64_t global_step_ = 0;  // env steps over all envs

  // per-env episode in progress
  std::vector<double> episode_oracle_, episode_train_;
  std::vector<int> episode_length_;
  nn::MatX<float> current_obs_;  // obs_dim x n_envs, normalised

  // workspaces
  nn::MlpCache<float> actor_cache_, critic_cache_;
  nn::MatX<float> actions_, final_obs_;
  nn::VecX<float> logp_, values_, final_value_;
  Eigen::MatrixXd next_raw_;
  Eigen::VectorXd rewards_;
  std::vector<double> action_;
};

}  // namespace clrvis
