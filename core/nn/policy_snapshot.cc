#include "core/nn/policy_snapshot.h"

#include <algorithm>
#include <cmath>

#include "core/nn/gaussian.h"

namespace clrvis {

Status PolicySnapshot::Validate() const {
  if (obs_dim <= 0 || obs_dim > 4096 || act_dim <= 0 || act_dim > 4096 || hidden.size() > 16) {
    return InvalidArgument("PolicyWeights v" + std::to_string(version) +
                           ": implausible sizes (obs_dim " + std::to_string(obs_dim) +
                           ", act_dim " + std::to_string(act_dim) + ", " +
                           std::to_string(hidden.size()) + " hidden layers)");
  }
  const nn::MlpSpec spec = ActorSpec();
  if (Status s = spec.Validate(); !s.ok()) {
    return InvalidArgument("PolicyWeights v" + std::to_string(version) + ": " + s.message());
  }
  const size_t want = static_cast<size_t>(spec.NumParams()) + static_cast<size_t>(act_dim);
  if (params.size() != want) {
    return InvalidArgument("policy v" + std::to_string(version) + " has " +
                           std::to_string(params.size()) + " parameters, its shape needs " +
                           std::to_string(want));
  }
  if (normalize_obs && (obs_mean.size() != static_cast<size_t>(obs_dim) ||
                        obs_var.size() != static_cast<size_t>(obs_dim))) {
    return InvalidArgument("policy v" + std::to_string(version) +
                           " has observation statistics of the wrong size");
  }
  for (double v : obs_var) {
    if (!(v >= 0) || !std::isfinite(v)) {
      return InvalidArgument("policy v" + std::to_string(version) +
                             " has a negative or "
                             "non-finite observation variance");
    }
  }
  for (float p : params) {
    if (!std::isfinite(p)) {
      return InvalidArgument("policy v" + std::to_string(version) + " has non-finite weights");
    }
  }
  return Status::Ok();
}

SnapshotPolicy::SnapshotPolicy(PolicySnapshot snapshot)
    : snapshot_(std::move(snapshot)),
      actor_(snapshot_.ActorSpec()),
      params_(Eigen::Map<const nn::VecX<float>>(
          snapshot_.params.data(), static_cast<Eigen::Index>(snapshot_.params.size()))),
      normalizer_(snapshot_.obs_dim, snapshot_.obs_clip),
      obs_(snapshot_.obs_dim, 1) {
  if (snapshot_.normalize_obs) {
    RunningMeanStd& stats = normalizer_.stats();
    stats.mean = Eigen::Map<const Eigen::VectorXd>(snapshot_.obs_mean.data(), snapshot_.obs_dim);
    stats.var = Eigen::Map<const Eigen::VectorXd>(snapshot_.obs_var.data(), snapshot_.obs_dim);
    stats.count = snapshot_.obs_count;
  }
}

void SnapshotPolicy::Forward(const double* obs) {
  if (snapshot_.normalize_obs) {
    normalizer_.Normalize(obs, obs_.col(0).data());
  } else {
    for (int i = 0; i < snapshot_.obs_dim; ++i) obs_(i, 0) = static_cast<float>(obs[i]);
  }
  actor_.Forward(params_.data(), obs_, &cache_);
}

double SnapshotPolicy::Sample(const double* obs, StreamRng* rng, double* action) {
  Forward(obs);
  const Eigen::Map<const nn::VecX<float>> log_std(params_.data() + actor_.spec().NumParams(),
                                                  snapshot_.act_dim);
  nn::GaussianSample<float>(cache_.z.back(), log_std, rng, &action_);
  nn::GaussianLogProb<float>(cache_.z.back(), log_std, action_, &logp_);
  for (int j = 0; j < snapshot_.act_dim; ++j) action[j] = action_(j, 0);
  return logp_(0);
}

void SnapshotPolicy::Mean(const double* obs, double* action) {
  Forward(obs);
  for (int j = 0; j < snapshot_.act_dim; ++j) action[j] = cache_.z.back()(j, 0);
}

}  // namespace clrvis
