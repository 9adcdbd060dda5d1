#include "learner/reward_learning.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace clrvis {

RewardFitter::RewardFitter(RewardModel* model, const ComparisonDataset* dataset, int batch_size,
                           uint64_t seed, uint64_t bootstrap_seed)
    : model_(model),
      dataset_(dataset),
      sampler_(dataset, bootstrap_seed),
      batch_size_(batch_size),
      rng_(seed) {}

StatusOr<FitStats> RewardFitter::FitEpochs(int epochs) {
  sampler_.Refresh();
  const double steps = epochs * std::ceil(sampler_.total_weight() / batch_size_);
  if (!(steps <= static_cast<double>(kMaxFitSteps))) {
    return FailedPrecondition(std::to_string(epochs) + " epochs over " +
                              std::to_string(sampler_.total_weight()) +
                              " comparisons are more than " + std::to_string(kMaxFitSteps) +
                              " minibatches; use reward_model.schedule: steps");
  }
  return FitRefreshed(static_cast<int>(steps));
}

StatusOr<FitStats> RewardFitter::Fit(int steps) {
  sampler_.Refresh();
  return FitRefreshed(steps);
}

StatusOr<FitStats> RewardFitter::FitRefreshed(int steps) {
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

void RewardFitter::SaveTo(BinaryWriter* out) const {
  out->U64(fitted_once_ ? 1 : 0);
  std::ostringstream rng;
  rng << rng_;
  out->Str(rng.str());
}

Status RewardFitter::LoadFrom(BinaryReader* in) {
  const bool fitted = in->U64() != 0;
  std::istringstream rng_text(in->Str());
  std::mt19937_64 rng;
  if (in->status().ok() && !(rng_text >> rng)) in->Fail("bad reward fitter RNG state");
  if (!in->status().ok()) return in->status();
  fitted_once_ = fitted;
  rng_ = rng;
  return Status::Ok();
}

namespace {

double PairwiseAgreement(const std::vector<double>& predicted, const std::vector<double>& oracle,
                         const std::vector<size_t>& subset, double min_gap) {
  double agree = 0, pairs = 0;
  for (size_t a = 0; a < subset.size(); ++a) {
    for (size_t b = a + 1; b < subset.size(); ++b) {
      const size_t i = subset[a], j = subset[b];
      const double d = oracle[i] - oracle[j];
      if (std::abs(d) <= min_gap) continue;
      pairs += 1;
      if ((predicted[i] - predicted[j]) * d > 0) agree += 1;
    }
  }
  return pairs > 0 ? agree / pairs : NAN;
}

}  // namespace

RewardAgreement MeasureAgreement(const std::vector<double>& predicted,
                                 const std::vector<double>& oracle, double min_gap) {
  RewardAgreement out;
  const size_t n = std::min(predicted.size(), oracle.size());
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  out.all = PairwiseAgreement(predicted, oracle, order, min_gap);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return oracle[a] > oracle[b]; });
  order.resize(n / 4);
  out.top_quarter = PairwiseAgreement(predicted, oracle, order, min_gap);
  return out;
}

}  // namespace clrvis
