// PpoLearner: the learner half of distributed PPO. Its rollouts are made by the run's
// rollout slots (core/rollout_slot.h): each update trains on exactly one rollout of
// ppo.n_envs * ppo.n_steps transitions, slot s contributing SampleShare(batch, slots, s)
// consecutive steps of its own. It keeps every slot's state (where the next rollout starts);
// actors step the slots with the policy the learner last published and send RolloutChunks,
// whose rows it places by slot and step, never by arrival: the rollout, and so every update, is
// the same whichever actor stepped which slot, in whatever order the chunks came.
//
// On-policy by construction: every accepted chunk was produced by the current parameters (the
// CLRVis loop checks the version), the observations are normalised with the very statistics
// the actors used (frozen for the rollout; the running statistics absorb the rollout's
// observations after the update and travel with the next weights), and the actors' own
// log-probabilities are the behaviour probabilities of the ratio.
//
// Per transition the chunk carries the next observation, so values, bootstrapping and the
// learned reward r(s') need nothing outside the chunk: V(s') bootstraps at a time-limit
// truncation and at the end of each slot's part of the rollout (where GAE is cut, as CleanRL
// cuts it at the end of its rollout per env), never at a termination. The training reward comes
// from the RewardSource at update time; the chunks' oracle rewards are read for the episode
// log only.
//
// Save()/Load() checkpoint the learner as it was at the last update (weights, Adam,
// normalisers, reward scaler, RNG, counters, every slot's state and episode in progress; a
// rollout half gathered is gathered again): a resumed learner continues bit for bit. Not
// thread-safe.
#pragma once

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/binary_io.h"
#include "core/nn/policy_snapshot.h"
#include "core/nn/running_stats.h"
#include "core/rollout_chunk.h"
#include "core/rollout_slot.h"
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
  int slots = 1;                  // the run's rollout slots
};

class PpoLearner {
 public:
  static StatusOr<std::unique_ptr<PpoLearner>> Create(const PpoLearnerOptions& options);

  // Validates a chunk (shapes, sizes, finite values, its slot and steps) and takes the steps of
  // it the rollout does not have yet; rows it has already (a chunk sent twice, or a slot
  // stepped again by another actor) are skipped. Returns the steps taken; a malformed chunk,
  // or one that leaves a gap in its slot, is an error and changes nothing. The caller has
  // checked that the chunk is of the current policy.
  StatusOr<int> AddChunk(const RolloutChunk& chunk);
  int needed() const;
  bool ready() const { return needed() == 0; }
  // whether slot `slot` has all of its steps of the rollout
  bool SlotFilled(uint32_t slot) const {
    return slot < share_.size() && filled_[slot] >= share_[slot];
  }
  // What is still to be stepped of the rollout: per slot with steps missing, how many and from
  // which state.
  struct Missing {
    uint32_t slot;
    int steps;
    SlotState from;
  };
  std::vector<Missing> MissingSteps() const;

  // GAE on the gathered rollout with rewards from `reward`, the PPO update, then the running
  // observation statistics take in the rollout. Episodes that ended in it are in log.
  Status Update(RewardSource* reward, UpdateLog* log);
  bool done() const { return update_ >= num_updates_; }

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
  int slots() const { return static_cast<int>(slots_.size()); }
  const SlotState& slot_state(int slot) const { return slots_[static_cast<size_t>(slot)]; }
  const nn::VecX<float>& params() const { return params_; }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }

 private:
  PpoLearner(const PpoLearnerOptions& options, const TaskSpec* spec, nn::Activation activation);

  PpoLearnerOptions options_;
  int obs_dim_, act_dim_;
  ActorCritic<float> agent_;
  nn::VecX<float> params_;
  std::unique_ptr<PpoUpdater> updater_;
  ObsNormalizer obs_norm_;      // running; frozen between updates (actors use it as published)
  RewardScaler reward_scaler_;  // one discounted return per slot
  std::mt19937_64 rng_;
  int batch_ = 0;
  int64_t num_updates_ = 0, update_ = 0, global_step_ = 0;

  // every slot: its state (where its next steps start), where the rollout being gathered
  // started it, its episode in progress (oracle and learned return, length)
  std::vector<SlotState> slots_, start_;
  std::vector<EpisodeRecord> episodes_;
  // the rollout being gathered, slot by slot: slot s's steps at columns offset_[s] ..
  // offset_[s] + share_[s], filled_[s] of them so far; raw observations, normalised at update
  std::vector<int> share_, offset_, filled_;
  size_t physics_size_ = 0;                 // of the slots' states, once the first chunk has said
  Eigen::MatrixXd raw_obs_, raw_next_obs_;  // obs_dim x batch
  std::vector<float> oracle_;               // batch, for the episode log only
  RolloutBuffer buffer_;

  // workspaces
  nn::MlpCache<float> critic_cache_;
  nn::MatX<float> next_norm_;
  Eigen::VectorXd rewards_;
};

}  // namespace clrvis
