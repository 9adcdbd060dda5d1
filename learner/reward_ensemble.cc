#include "learner/reward_ensemble.h"

#include "core/random.h"

namespace clrvis {

RewardEnsemble::RewardEnsemble(int obs_dim, const RewardModelConfig& config,
                               const ComparisonDataset* dataset, uint64_t seed, ThreadPool* pool)
    : config_(config) {
  const int k_members = std::max(1, config.ensemble);
  for (int k = 0; k < k_members; ++k) {
    const uint64_t index = static_cast<uint64_t>(k);
    // member 0: the single model's seeds; a bootstrap only in an ensemble
    const uint64_t model_seed =
        k == 0 ? seed ^ 0x7265776172640000ull : SeedOf(seed, "reward-member", {index});
    const uint64_t fit_seed = k == 0 ? seed ^ 0xf17ull : SeedOf(seed, "reward-fit", {index});
    const uint64_t bootstrap = k_members > 1 ? SeedOf(seed, "reward-bootstrap", {index}) : 0;
    members_.push_back(std::make_unique<RewardModel>(obs_dim, config, model_seed));
    members_.back()->set_pool(pool);
    fitters_.push_back(std::make_unique<RewardFitter>(members_.back().get(), dataset,
                                                      config.batch_size, fit_seed, bootstrap));
  }
}

StatusOr<FitStats> RewardEnsemble::Fit() {
  const bool first = !fitted_once();
  FitStats stats;
  int steps = 0;
  for (size_t k = 0; k < fitters_.size(); ++k) {
    RewardFitter& fitter = *fitters_[k];
    CLRVIS_ASSIGN_OR_RETURN(
        const FitStats s,
        config_.by_epochs()
            ? fitter.FitEpochs(first ? config_.initial_epochs : config_.epochs_per_round)
            : fitter.Fit(first ? config_.initial_steps : config_.steps_per_round));
    if (k == 0) stats = s;
    steps += s.steps;
  }
  stats.steps = steps;
  return stats;
}

void RewardEnsemble::Predict(const nn::MatX<float>& states, nn::VecX<float>* rewards) {
  members_.front()->Predict(states, rewards);
  if (members_.size() == 1) return;  // the single model, bit for bit
  for (size_t k = 1; k < members_.size(); ++k) {
    members_[k]->Predict(states, &member_rewards_);
    *rewards += member_rewards_;
  }
  *rewards /= static_cast<float>(members_.size());
}

RewardNetWeights RewardEnsemble::Weights(uint64_t version, uint32_t round) const {
  RewardNetWeights w = members_.front()->Weights(version, round);
  for (size_t k = 1; k < members_.size(); ++k) {
    const nn::VecX<float>& p = members_[k]->params();
    w.member_params.insert(w.member_params.end(), p.data(), p.data() + p.size());
  }
  return w;
}

void RewardEnsemble::SaveTo(BinaryWriter* out) const {
  out->U64(members_.size());
  for (size_t k = 0; k < members_.size(); ++k) {
    members_[k]->SaveTo(out);
    fitters_[k]->SaveTo(out);
  }
}

Status RewardEnsemble::LoadFrom(BinaryReader* in) {
  const uint64_t n = in->U64();
  if (!in->status().ok()) return in->status();
  if (n != members_.size()) {
    return InvalidArgument("the checkpoint's reward model has " + std::to_string(n) +
                           " members, the config's reward_model.ensemble " +
                           std::to_string(members_.size()));
  }
  for (size_t k = 0; k < members_.size(); ++k) {
    CLRVIS_RETURN_IF_ERROR(members_[k]->LoadFrom(in));
    CLRVIS_RETURN_IF_ERROR(fitters_[k]->LoadFrom(in));
  }
  return Status::Ok();
}

}  // namespace clrvis
