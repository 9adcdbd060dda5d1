#include "core/nn/reward_net.h"

#include <cmath>

namespace clrvis {

Status RewardNetWeights::Validate() const {
  const std::string what = "RewardModelWeights v" + std::to_string(version);
  if (spec.input < 1 || spec.input > 4096 || spec.output != 1 || spec.hidden.size() > 16) {
    return InvalidArgument(what + ": implausible shape (" + std::to_string(spec.input) +
                           " inputs, " + std::to_string(spec.output) + " outputs, " +
                           std::to_string(spec.hidden.size()) + " hidden layers)");
  }
  for (int h : spec.hidden) {
    if (h < 1 || h > 4096) {
      return InvalidArgument(what + ": hidden width " + std::to_string(h) + " outside 1..4096");
    }
  }
  if (Status s = spec.Validate(); !s.ok()) return InvalidArgument(what + ": " + s.message());
  if (params.size() != static_cast<size_t>(spec.NumParams()) ||
      input_mean.size() != static_cast<size_t>(spec.input) ||
      input_std.size() != static_cast<size_t>(spec.input)) {
    return InvalidArgument(what + " has vectors of the wrong size");
  }
  if (member_params.size() % params.size() != 0 ||
      member_params.size() / params.size() > static_cast<size_t>(kMaxMembers - 1)) {
    return InvalidArgument(what + " has members' weights of the wrong size (at most " +
                           std::to_string(kMaxMembers) + " members of " +
                           std::to_string(params.size()) + " weights)");
  }
  for (const std::vector<float>* weights : {&params, &member_params}) {
    for (float p : *weights) {
      if (!std::isfinite(p)) return InvalidArgument(what + " has non-finite weights");
    }
  }
  for (size_t i = 0; i < input_std.size(); ++i) {
    if (!(input_std[i] > 0) || !std::isfinite(input_std[i]) || !std::isfinite(input_mean[i])) {
      return InvalidArgument(what + " has invalid input statistics");
    }
  }
  return Status::Ok();
}

RewardNetWeights RewardNetWeights::Member(int k) const {
  RewardNetWeights w = *this;
  w.member_params.clear();
  if (k > 0) {
    const auto begin = member_params.begin() + static_cast<std::ptrdiff_t>((k - 1) * params.size());
    w.params.assign(begin, begin + static_cast<std::ptrdiff_t>(params.size()));
  }
  return w;
}

RewardNet::RewardNet(nn::MlpSpec spec)
    : mlp_(std::move(spec)),
      params_(nn::VecX<float>::Zero(mlp_.spec().NumParams())),
      mean_(Eigen::VectorXd::Zero(mlp_.spec().input)),
      std_(Eigen::VectorXd::Ones(mlp_.spec().input)) {}

StatusOr<std::unique_ptr<RewardNet>> RewardNet::FromWeights(const RewardNetWeights& w) {
  CLRVIS_RETURN_IF_ERROR(w.Validate());
  auto net = std::make_unique<RewardNet>(w.spec);
  CLRVIS_RETURN_IF_ERROR(net->Load(w));
  return net;
}

Status RewardNet::Load(const RewardNetWeights& w) {
  const nn::MlpSpec& s = mlp_.spec();
  if (w.spec.input != s.input || w.spec.hidden != s.hidden || w.spec.output != s.output ||
      w.spec.activation != s.activation) {
    return InvalidArgument("RewardModelWeights v" + std::to_string(w.version) +
                           " has another shape than this reward model");
  }
  CLRVIS_RETURN_IF_ERROR(w.Validate());
  params_ = Eigen::Map<const nn::VecX<float>>(w.params.data(), params_.size());
  mean_ = Eigen::Map<const Eigen::VectorXd>(w.input_mean.data(), s.input);
  std_ = Eigen::Map<const Eigen::VectorXd>(w.input_std.data(), s.input);
  return Status::Ok();
}

RewardNetWeights RewardNet::Weights(uint64_t version, uint32_t round) const {
  RewardNetWeights w;
  w.version = version;
  w.round = round;
  w.spec = mlp_.spec();
  w.input_mean.assign(mean_.data(), mean_.data() + mean_.size());
  w.input_std.assign(std_.data(), std_.data() + std_.size());
  w.params.assign(params_.data(), params_.data() + params_.size());
  return w;
}

int RewardNet::embedding_dim() const {
  const nn::MlpSpec& s = mlp_.spec();
  return s.hidden.empty() ? s.input : s.hidden.back();
}

void RewardNet::SetInputStatistics(const Eigen::MatrixXd& states) {
  if (states.cols() == 0) return;
  mean_ = states.rowwise().mean();
  std_ = ((states.colwise() - mean_).array().square().rowwise().mean()).sqrt().max(1e-3);
}

void RewardNet::Standardise(const Eigen::Ref<const nn::MatX<float>>& raw,
                            nn::MatX<float>* out) const {
  out->resize(raw.rows(), raw.cols());
  for (Eigen::Index j = 0; j < raw.cols(); ++j) {
    for (Eigen::Index i = 0; i < raw.rows(); ++i) {
      (*out)(i, j) = static_cast<float>((raw(i, j) - mean_(i)) / std_(i));
    }
  }
}

void RewardNet::Predict(const nn::MatX<float>& states, nn::VecX<float>* rewards) {
  Standardise(states, &x_);
  mlp_.Forward(params_.data(), x_, &cache_);
  *rewards = cache_.z.back().row(0).transpose();
}

void RewardNet::Embed(const nn::MatX<float>& states, nn::MatX<float>* embedding) {
  Standardise(states, &x_);
  mlp_.Forward(params_.data(), x_, &cache_);
  *embedding = mlp_.Penultimate(cache_);
}

}  // namespace clrvis
