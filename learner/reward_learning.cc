#include "learner/reward_learning.h"

#include <cmath>

namespace clrvis {

RewardFitter::RewardFitter(RewardModel* model, const ComparisonDataset* dataset, int batch_size,
                           uint64_t seed)
    : model_(model), dataset_(dataset), sampler_(dataset), batch_size_(batch_size), rng_(seed) {}

int RewardFitter::StepsForEpochs(int epochs) const {
  const double pairs = sampler_.total_weight();
  return static_cast<int>(epochs * std::ceil(pairs / batch_size_));
}

StatusOr<FitStats> RewardFitter::Fit(int steps) {
  sampler_.Refresh();
  FitStats stats;
  stats.implied_comparisons = sampler_.total_weight();
  if (stats.implied_comparisons == 0) return FailedPrecondition("no feedback to fit on yet");
  if (!fitted_once_) {
    model_->SetInputStatistics(dataset_->AllStates());
    fitted_once_ = true;
  }
  for (int k = 0; k < steps; ++k) {
    CLRVIS_RETURN_IF_ERROR(sampler_.Sample(batch_size_, &rng_, &batch_));
    const double loss = model_->TrainStep(batch_);
    if (k == 0) stats.first_loss = loss;
    stats.last_loss = loss;
  }
  stats.steps = steps;
  return stats;
}

}  // namespace clrvis
