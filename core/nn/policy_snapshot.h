// PolicySnapshot: everything an actor needs to act as the learner's current policy: the actor
// MLP's shape and flat parameters (layers, then log_std), and the observation statistics it
// was trained under. It is what PolicyWeights carries (core/dds/weights_msg.h converts);
// Validate() rejects one whose sizes are implausible or do not fit its own shape, so a
// malformed sample is never applied. Plain value type.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/nn/mlp.h"
#include "core/nn/running_stats.h"
#include "core/random.h"
#include "core/status.h"

namespace clrvis {

struct PolicySnapshot {
  uint64_t version = 0;
  std::string env;
  int obs_dim = 0, act_dim = 0;
  std::vector<int> hidden;
  nn::Activation activation = nn::Activation::kTanh;
  bool normalize_obs = true;
  std::vector<double> obs_mean, obs_var;
  double obs_count = 0, obs_clip = 10.0;
  std::vector<float> params;  // actor MLP then log_std

  nn::MlpSpec ActorSpec() const { return {obs_dim, hidden, act_dim, activation}; }
  Status Validate() const;
};

// Acts with a snapshot: normalise, actor forward, Gaussian sample (or the mean). Owns its
// workspaces; one per thread.
class SnapshotPolicy {
 public:
  explicit SnapshotPolicy(PolicySnapshot snapshot);
  // action[act_dim] from raw obs[obs_dim]; returns the log-probability of the sampled action
  double Sample(const double* obs, StreamRng* rng, double* action);
  void Mean(const double* obs, double* action);
  const PolicySnapshot& snapshot() const { return snapshot_; }

 private:
  void Forward(const double* obs);

  PolicySnapshot snapshot_;
  nn::Mlp<float> actor_;
  nn::VecX<float> params_;    // aligned copy
  ObsNormalizer normalizer_;  // the statistics of the snapshot, as the learner normalised
  nn::MlpCache<float> cache_;
  nn::MatX<float> obs_, action_;
  nn::VecX<float> logp_;
};

}  // namespace clrvis
