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
  if (initial_steps < 0 || steps_per_round < 0) {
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
  f->Read("steps_per_round", &out->steps_per_round);
  f->Read("random_response", &out->random_response);
}

namespace {
nn::MlpSpec SpecOf(int obs_dim, const RewardModelConfig& c) {
  auto activation = nn::ParseActivation(c.activation);
  return {obs_dim, c.hidden, 1, activation.ok() ? *activation : nn::Activation::kRelu};
}
}  // namespace

RewardModel::RewardModel(int obs_dim, const RewardModelConfig& config, uint64_t seed)
    : net_(SpecOf(obs_dim, config)),
      random_response_(config.random_response),
      grad_(net_.spec().NumParams()),
      adam_(net_.spec().NumParams(), {config.learning_rate, 0.9, 0.999, 1e-8}) {
  std::mt19937_64 rng(seed);
  // orthogonal init, sqrt(2) gains for ReLU hidden layers, 1 on the output
  std::vector<double> gains(static_cast<size_t>(net_.spec().num_layers()), std::sqrt(2.0));
  gains[gains.size() - 1] = 1.0;
  nn::OrthogonalInit(net_.spec(), gains, &rng, net_.params().data());
}

double RewardModel::LossAndGradient(const float* params, const PairBatch& batch, float* grad) {
  const Eigen::Index n = batch.first.cols();
  const nn::Mlp<float>& mlp = net_.mlp();
  net_.Standardise(batch.first, &x0_);
  net_.Standardise(batch.second, &x1_);
  mlp.Forward(params, x0_, &cache0_);
  mlp.Forward(params, x1_, &cache1_);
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
  mlp.Backward(params, d0_, &cache0_, grad);
  mlp.Backward(params, d1_, &cache1_, grad);
  return loss;
}

double RewardModel::TrainStep(const PairBatch& batch) {
  grad_.setZero();
  const double loss = LossAndGradient(net_.params().data(), batch, grad_.data());
  adam_.Step(grad_.data(), net_.params().data());
  return loss;
}

void RewardModel::SaveTo(BinaryWriter* out) const {
  out->F32Vec(net_.params());
  out->F32Vec(adam_.m());
  out->F32Vec(adam_.v());
  out->I64(adam_.step());
  out->F64Vec(net_.input_mean());
  out->F64Vec(net_.input_std());
}

Status RewardModel::LoadFrom(BinaryReader* in) {
  // everything into temporaries: a bad part changes nothing
  RewardNetWeights weights = net_.Weights(0, 0);
  weights.params = in->F32s();
  nn::VecX<float> m(adam_.m().size()), v(adam_.v().size());
  in->F32sInto(m.data(), static_cast<size_t>(m.size()), "reward model Adam first moments");
  in->F32sInto(v.data(), static_cast<size_t>(v.size()), "reward model Adam second moments");
  const int64_t step = in->I64();
  weights.input_mean = in->F64s();
  weights.input_std = in->F64s();
  if (!in->status().ok()) return in->status();
  CLRVIS_RETURN_IF_ERROR(net_.Load(weights));
  adam_.m() = m;
  adam_.v() = v;
  adam_.step() = step;
  return Status::Ok();
}

}  // namespace clrvis
