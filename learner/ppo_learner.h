// PpoLearner: the learner half of distributed PPO. Actors step their environments with the
// policy the learner last published (PolicyWeights) and send RolloutChunks; the learner
// gathers exactly one rollout's worth of transitions (ppo.n_envs * ppo.n_steps, as the
// single-process PpoTrainer) from chunks of that policy, then runs the same PpoUpdater on it.
//
// On-policy by construction: every accepted chunk was produced by the current parameters (the
// CLRVis loop checks the version), the observations are normalised with the very statistics
// the actors used (frozen for the rollout; the running statistics absorb the rollout's
// observations after the update and travel with the next weights), and the actors' own
// log-probabilities are the behaviour probabilities of the ratio.
//
// Per transition the chunk carries the next observation, so values, bootstrapping and the
// learned reward r(s') need nothing outside the chunk: V(s') bootstraps at a time-limit
// truncation and at the end of each chunk (where GAE is cut, as CleanRL cuts it at the end of
// its rollout), never at a termination. The training reward comes from the RewardSource at
// update time; the chunk's oracle rewards are read for the episode log only.
//
// Save()/Load() checkpoint at update boundaries (weights, Adam, normalisers, reward scaler,
// RNG, counters): a resumed learner continues bit for bit on the same chunks. Not thread-safe.
#pragma once

#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/binary_io.h"
#include "core/nn/policy_snapshot.h"
#include "core/nn/running_stats.h"
#include "core/rollout_chunk.h"
#include "learner/actor_critic.h"
#include "learner/ppo_config.h"
#include "learner/ppo_update.h"
#include "learner/reward_source.h"
#include "learner/update_log.h"

namespace clrvis {

struct PpoLearnerOptions {
  std::string env;
  uint64_t seed = 0;
  PpoConfig ppo;
  int64_t total_steps = 1000000;  // sets the number of updates (and the LR schedule)
};

class PpoLearner {
 public:
  static StatusOr<std::unique_ptr<PpoLearner>> Create(const PpoLearnerOptions& options);

  // Validates a chunk (shapes, sizes, finite values) and takes as many of its steps as the
  // rollout still needs. Returns the steps taken; a malformed chunk is an error and changes
  // nothing. The caller has checked that the chunk is of the current policy.
  StatusOr<int> AddChunk(const RolloutChunk& chunk);
  int needed() const { return batch_ - filled_; }
  bool ready() const { return filled_ == batch_; }

  // GAE on the gathered rollout with rewards from `reward`, the PPO update, then the running
  // observation statistics take in the rollout. Episodes that ended in it are in log.
  Status Update(RewardSource* reward, UpdateLog* log);
  bool done() const { return update_ >= num_updates_; }

  // Drops a partly gathered rollout (e.g. the reward model changed under it).
  void DiscardPartial();

  // The current policy with the statistics actors must normalise with, tagged `version`.
  PolicySnapshot Policy(uint64_t version) const;

  Status Save(const std::string& path) const;
  Status Load(const std::string& path);
  // the same, as one part of a larger checkpoint; a bad part changes nothing
  void SaveTo(BinaryWriter* out) const;
  Status LoadFrom(BinaryReader* in, const std::string& name);

  int64_t update() const { return update_; }
  int64_t num_updates() const { return num_updates_; }
  int64_t global_step() const { return global_step_; }  // transitions trained on
  int batch() const { return batch_; }
  const nn::VecX<float>& params() const { return params_; }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }

 private:
  PpoLearner(const PpoLearnerOptions& options, const TaskSpec* spec, nn::Activation activation);
  int Stream(const std::string& actor_id, uint32_t env_index);

  PpoLearnerOptions options_;
  int obs_dim_, act_dim_;
  ActorCritic<float> agent_;
  nn::VecX<float> params_;
  std::unique_ptr<PpoUpdater> updater_;
  ObsNormalizer obs_norm_;  // running; frozen between updates (actors use it as published)
  RewardScaler reward_scaler_;
  std::map<std::string, int> streams_;  // "actor/env" -> reward-scaler return slot
  std::mt19937_64 rng_;
  int batch_ = 0;
  int64_t num_updates_ = 0, update_ = 0, global_step_ = 0;

  // the rollout being gathered: raw observations, then normalised at update time
  int filled_ = 0;
  Eigen::MatrixXd raw_obs_, raw_next_obs_;  // obs_dim x batch
  std::vector<int> stream_of_;              // batch
  std::vector<uint8_t> cut_;                // 1 at the last step taken from a chunk
  // at a chunk's first step that does not continue its stream's last chunk, the stream's
  // episode log restarts: from the episode's start (it is logged when it ends) or midway (not)
  enum class LogRestart : uint8_t { kNone, kEpisodeStart, kMidEpisode };
  std::vector<LogRestart> restart_;
  std::vector<float> oracle_;  // batch, for the episode log only
  RolloutBuffer buffer_;
  // per stream: the episode in progress (oracle return, learned return, length)
  std::vector<EpisodeRecord> episodes_;
  std::vector<int64_t> expected_step_;  // per stream: episode_step the next chunk should have

  // workspaces
  nn::MlpCache<float> critic_cache_;
  nn::MatX<float> next_norm_;
  Eigen::VectorXd rewards_;
};

}  // namespace clrvis
