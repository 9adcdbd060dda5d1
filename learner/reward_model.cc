#include "learner/reward_model.h"

#include <cmath>

#include "core/yaml_fields.h"

namespace clrvis {

Status RewardModelConfig::Validate(const std::string& file) const {
  for (int h : hidden) {
    if (h < 1 || h > 4096) return FieldError(file, "reward_model.hidden", "widths in 1..4096");
  }
  if (activation != "tanh" && activation != "relu") {
    return FieldError(file, "reward_model.activation", "tanh or relu, got '" + activation + "'");
  }
  if (!(learning_rate > 0 && learning_rate < 1)) {
    return FieldError(file, "reward_model.learning_rate", "a value in (0, 1)");
  }
  if (batch_size < 1) return FieldError(file, "reward_model.batch_size", "a positive integer");
  if (!(random_response >= 0 && random_response < 1)) {
    return FieldError(file, "reward_model.random_response", "a probability in [0, 1)");
  }
  if (initial_steps < 0 || steps_per_iteration < 0) {
    return FieldError(file, "reward_model.initial_steps", "non-negative step counts");
  }
  return Status::Ok();
}

void ReadFields(YamlFields* f, RewardModelConfig* out) {
  f->Read("hidden", &out->hidden);
  f->Read("activation", &out->activation);
  f->Read("learning_rate", &out->learning_rate);
  f->Read("batch_size", &out->batch_size);
  f->Read("initial_steps", &out->initial_steps);
  f->Read("steps_per_iteration", &out->steps_per_iteration);
  f->Read("random_response", &out->random_response);
}

namespace {
nn::MlpSpec SpecOf(int obs_dim, const RewardModelConfig& c) {
  auto activation = nn::ParseActivation(c.activation);
  return {obs_dim, c.hidden, 1, activation.ok() ? *activation : nn::Activation::kRelu};
}
}  // namespace

RewardModel::RewardModel(int obs_dim, const RewardModelConfig& config, uint64_t seed)
    : spec_(SpecOf(obs_dim, config)),
      random_response_(config.random_response),
      mlp_(spec_),
      params_(spec_.NumParams()),
      grad_(spec_.NumParams()),
      adam_(spec_.NumParams(), {config.learning_rate, 0.9, 0.999, 1e-8}),
      mean_(Eigen::VectorXd::Zero(obs_dim)),
      std_(Eigen::VectorXd::Ones(obs_dim)) {
  std::mt19937_64 rng(seed);
  // orthogonal init, sqrt(2) gains for ReLU hidden layers, 1 on the output
  std::vector<double> gains(static_cast<size_t>(spec_.num_layers()), std::sqrt(2.0));
  gains[gains.size() - 1] = 1.0;
  nn::OrthogonalInit(spec_, gains, &rng, params_.data());
}

void RewardModel::SetInputStatistics(const Eigen::MatrixXd& states) {
  if (states.cols() == 0) return;
  mean_ = states.rowwise().mean();
  std_ = ((states.colwise() - mean_).array().square().rowwise().mean()).sqrt().max(1e-3);
}

void RewardModel::Standardise(const nn::MatX<float>& raw, nn::MatX<float>* out) const {
  out->resize(raw.rows(), raw.cols());
  for (Eigen::Index j = 0; j < raw.cols(); ++j) {
    for (Eigen::Index i = 0; i < raw.rows(); ++i) {
      (*out)(i, j) = static_cast<float>((raw(i, j) - mean_(i)) / std_(i));
    }
  }
}

void RewardModel::Predict(const nn::MatX<float>& states, nn::VecX<float>* rewards) {
  Standardise(states, &x0_);
  mlp_.Forward(params_.data(), x0_, &cache0_);
  *rewards = cache0_.z.back().row(0).transpose();
}

void RewardModel::Embed(const nn::MatX<float>& states, nn::MatX<float>* embedding) {
  Standardise(states, &x0_);
  mlp_.Forward(params_.data(), x0_, &cache0_);
  *embedding = mlp_.Penultimate(cache0_);
}

double RewardModel::LossAndGradient(const float* params, const PairBatch& batch, float* grad) {
  const Eigen::Index n = batch.first.cols();
  Standardise(batch.first, &x0_);
  Standardise(batch.second, &x1_);
  mlp_.Forward(params, x0_, &cache0_);
  mlp_.Forward(params, x1_, &cache1_);
  d0_.resize(1, n);
  d1_.resize(1, n);
  double loss = 0;
  for (Eigen::Index b = 0; b < n; ++b) {
    const double logit = static_cast<double>(cache0_.z.back()(0, b)) - cache1_.z.back()(0, b);
    const double y = batch.preference(b);
    double d_logit = 0;
    if (random_response_ == 0) {
      // loss = softplus(logit) - y * logit, stable for any logit; d/d_logit = sigmoid - y
      const double softplus =
          logit > 0 ? logit + std::log1p(std::exp(-logit)) : std::log1p(std::exp(logit));
      loss += (softplus - y * logit) / n;
      d_logit = (1.0 / (1.0 + std::exp(-logit)) - y) / n;
    } else {
      // P = e/2 + (1 - e) sigmoid stays in [e/2, 1 - e/2], so the logs are finite;
      // dP/d_logit = (1 - e) sigmoid (1 - sigmoid)
      const double e = random_response_;
      const double sig = 1.0 / (1.0 + std::exp(-logit));
      const double p = 0.5 * e + (1 - e) * sig;
      loss += -(y * std::log(p) + (1 - y) * std::log(1 - p)) / n;
      d_logit = (p - y) / (p * (1 - p)) * (1 - e) * sig * (1 - sig) / n;
    }
    // d_logit_d_r0 = 1, d_logit_d_r1 = -1
    d0_(0, b) = static_cast<float>(d_logit);
    d1_(0, b) = static_cast<float>(-d_logit);
  }
  mlp_.Backward(params, d0_, &cache0_, grad);
  mlp_.Backward(params, d1_, &cache1_, grad);
  return loss;
}

double RewardModel::TrainStep(const PairBatch& batch) {
  grad_.setZero();
  const double loss = LossAndGradient(params_.data(), batch, grad_.data());
  adam_.Step(grad_.data(), params_.data());
  return loss;
}

msg::RewardModelWeights RewardModel::ToMessage(uint64_t version, uint32_t iteration) const {
  msg::RewardModelWeights m;
  m.version(version);
  m.iteration(iteration);
  m.obs_dim(static_cast<uint32_t>(spec_.input));
  m.hidden(std::vector<uint32_t>(spec_.hidden.begin(), spec_.hidden.end()));
  m.activation(nn::ActivationName(spec_.activation));
  m.input_mean(std::vector<double>(mean_.data(), mean_.data() + mean_.size()));
  m.input_std(std::vector<double>(std_.data(), std_.data() + std_.size()));
  m.params(std::vector<float>(params_.data(), params_.data() + params_.size()));
  return m;
}

Status RewardModel::FromMessage(const msg::RewardModelWeights& m) {
  const std::string what = "RewardModelWeights v" + std::to_string(m.version());
  if (m.obs_dim() != static_cast<uint32_t>(spec_.input) ||
      m.hidden() != std::vector<uint32_t>(spec_.hidden.begin(), spec_.hidden.end()) ||
      m.activation() != nn::ActivationName(spec_.activation)) {
    return InvalidArgument(what + " has another shape than this reward model");
  }
  if (m.params().size() != static_cast<size_t>(params_.size()) ||
      m.input_mean().size() != static_cast<size_t>(spec_.input) ||
      m.input_std().size() != static_cast<size_t>(spec_.input)) {
    return InvalidArgument(what + " has vectors of the wrong size");
  }
  for (float p : m.params()) {
    if (!std::isfinite(p)) return InvalidArgument(what + " has non-finite weights");
  }
  for (size_t i = 0; i < m.input_std().size(); ++i) {
    if (!(m.input_std()[i] > 0) || !std::isfinite(m.input_mean()[i])) {
      return InvalidArgument(what + " has invalid input statistics");
    }
  }
  params_ = Eigen::Map<const nn::VecX<float>>(m.params().data(), params_.size());
  mean_ = Eigen::Map<const Eigen::VectorXd>(m.input_mean().data(), spec_.input);
  std_ = Eigen::Map<const Eigen::VectorXd>(m.input_std().data(), spec_.input);
  return Status::Ok();
}

}  // namespace clrvis
