// Reward learning from the comparison dataset: RewardFitter runs the paper's schedule of
// reward-model training (initial_steps on the first feedback, steps_per_round after each
// later one, or DRLHP's epochs over the comparisons; minibatches drawn by PairSampler), and
// RewardModelSource plugs the model into PPO as its RewardSource. Neither ever sees the oracle
// reward. Not thread-safe.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "core/binary_io.h"
#include "learner/pair_sampler.h"
#include "learner/reward_model.h"
#include "learner/reward_source.h"

namespace clrvis {

struct FitStats {
  int steps = 0;
  double first_loss = 0, last_loss = 0;  // minibatch losses at the first and last step
  double implied_comparisons = 0;        // size of the (never materialised) comparison set
};

class RewardFitter {
 public:
  // bootstrap_seed: the sampler's (pair_sampler.h; 0: none)
  RewardFitter(RewardModel* model, const ComparisonDataset* dataset, int batch_size, uint64_t seed,
               uint64_t bootstrap_seed = 0);

  // Trains `steps` minibatches on everything in the dataset now. On the first call the input
  // standardisation is fixed from the dataset's states.
  StatusOr<FitStats> Fit(int steps);
  // `epochs` passes over the comparison set as it is now (DRLHP's schedule): ceil(comparisons /
  // batch) minibatches each. An error if that is more than kMaxFitSteps.
  StatusOr<FitStats> FitEpochs(int epochs);
  static constexpr int64_t kMaxFitSteps = 100000000;

  bool fitted_once() const { return fitted_once_; }

  // Whether it has fitted and its minibatch stream, as one part of a larger checkpoint; a bad
  // part changes nothing.
  void SaveTo(BinaryWriter* out) const;
  Status LoadFrom(BinaryReader* in);

 private:
  StatusOr<FitStats> FitRefreshed(int steps);  // Fit on the sampler as last refreshed

  RewardModel* model_;
  const ComparisonDataset* dataset_;
  PairSampler sampler_;
  int batch_size_;
  std::mt19937_64 rng_;
  PairBatch batch_;
  bool fitted_once_ = false;
};

// How well a reward model orders states the way the oracle does, for the run's logs only: the
// fraction of state pairs whose oracle rewards differ by more than `min_gap` that `predicted`
// orders the same way (0.5 is chance), over all pairs, and over the pairs within the top
// quarter of the states by oracle reward (the precision near the goal that separates a good
// policy from the oracle's). NaN where there is no such pair.
struct RewardAgreement {
  double all = NAN, top_quarter = NAN;
};
RewardAgreement MeasureAgreement(const std::vector<double>& predicted,
                                 const std::vector<double>& oracle, double min_gap = 1e-6);

// r_hat(s') for PPO; PPO's reward scaling then normalises it as CleanRL does for rewards.
class RewardModelSource : public RewardSource {
 public:
  explicit RewardModelSource(RewardModel* model) : model_(model) {}
  void Rewards(const Eigen::MatrixXd& next_obs, Eigen::VectorXd* rewards) override {
    states_ = next_obs.cast<float>();
    model_->Predict(states_, &predicted_);
    *rewards = predicted_.cast<double>();
  }
  const char* name() const override { return "reward_model"; }

 private:
  RewardModel* model_;
  nn::MatX<float> states_;
  nn::VecX<float> predicted_;
};

}  // namespace clrvis
