// RewardEnsemble: the learner's reward model. One RewardModel (the paper's CLRVis and DRLHP), or
// K of them (reward_model.ensemble), each fitted on its own bootstrap of the comparisons
// (pair_sampler.h) from its own initialisation: the ensemble of reward predictors Christiano et
// al. (2017) use, whose disagreement selects DRLHP's queries (labeler/drlhp.h). r_hat(s), for PPO
// and the held-out agreement, is the members' mean; every member fits on the same schedule
// (reward_model.schedule). The weights it publishes carry every member (RewardNetWeights'
// member_params); the embedder joins member 0's embedding to its map.
//
// A one-member ensemble is the single model as it always was: the same seeds, no bootstrap, the
// same bits. Members k >= 1 (and member 0 of a larger ensemble's bootstrap) draw their seeds
// from the run's (SeedOf(seed, "reward-member" | "reward-fit" | "reward-bootstrap", {k})). Not
// thread-safe.
#pragma once

#include <memory>
#include <vector>

#include "core/binary_io.h"
#include "learner/comparison_dataset.h"
#include "learner/reward_learning.h"
#include "learner/reward_model.h"

namespace clrvis {

class ThreadPool;

class RewardEnsemble {
 public:
  RewardEnsemble(int obs_dim, const RewardModelConfig& config, const ComparisonDataset* dataset,
                 uint64_t seed, ThreadPool* pool = nullptr);

  // Every member's fit on the dataset as it is now: the first fit's budget or a later one's, as
  // the config's schedule says. The stats are member 0's (steps: every member's).
  StatusOr<FitStats> Fit();
  bool fitted_once() const { return fitters_.front()->fitted_once(); }

  // The members' mean r_hat(s) for each column of raw states (obs_dim x B).
  void Predict(const nn::MatX<float>& states, nn::VecX<float>* rewards);
  // What the embedder and the labeler receive: member 0's network and every member's weights.
  RewardNetWeights Weights(uint64_t version, uint32_t round) const;

  int size() const { return static_cast<int>(members_.size()); }
  RewardModel& member(int k) { return *members_[static_cast<size_t>(k)]; }
  const RewardModel& member(int k) const { return *members_[static_cast<size_t>(k)]; }

  // Every member's model and fitter, as one part of a larger checkpoint; one of another size is
  // refused (the learner then stops: it never goes on from a half-loaded ensemble).
  void SaveTo(BinaryWriter* out) const;
  Status LoadFrom(BinaryReader* in);

 private:
  RewardModelConfig config_;
  std::vector<std::unique_ptr<RewardModel>> members_;
  std::vector<std::unique_ptr<RewardFitter>> fitters_;
  nn::VecX<float> member_rewards_;
};

// r_hat(s) for PPO; PPO's reward scaling then normalises it as CleanRL does for rewards.
class RewardEnsembleSource : public RewardSource {
 public:
  explicit RewardEnsembleSource(RewardEnsemble* ensemble) : ensemble_(ensemble) {}
  void Rewards(const Eigen::MatrixXd& next_obs, Eigen::VectorXd* rewards) override {
    states_ = next_obs.cast<float>();
    ensemble_->Predict(states_, &predicted_);
    *rewards = predicted_.cast<double>();
  }
  const char* name() const override { return "reward_model"; }

 private:
  RewardEnsemble* ensemble_;
  nn::MatX<float> states_;
  nn::VecX<float> predicted_;
};

}  // namespace clrvis
