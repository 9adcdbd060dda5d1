#include "learner/reward_model.h"

#include <cmath>

#include "core/thread_pool.h"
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
  if (schedule != "steps" && schedule != "epochs") {
    return FieldError(file, "reward_model.schedule", "steps or epochs, got '" + schedule + "'");
  }
  if (initial_steps < 0 || steps_per_round < 0) {
    return FieldError(file, "reward_model.initial_steps", "non-negative step counts");
  }
  if (initial_epochs < 0 || initial_epochs > 100000) {
    return FieldError(file, "reward_model.initial_epochs", "an epoch count in 0..100000");
  }
  if (epochs_per_round < 0 || epochs_per_round > 100000) {
    return FieldError(file, "reward_model.epochs_per_round", "an epoch count in 0..100000");
  }
  if (ensemble < 1 || ensemble > RewardNetWeights::kMaxMembers) {
    return FieldError(file, "reward_model.ensemble",
                      "a member count in 1.." + std::to_string(RewardNetWeights::kMaxMembers));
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
  f->Read("schedule", &out->schedule);
  f->Read("initial_epochs", &out->initial_epochs);
  f->Read("epochs_per_round", &out->epochs_per_round);
  f->Read("random_response", &out->random_response);
  f->Read("ensemble", &out->ensemble);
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

void RewardModel::ShardLossAndGradient(const float* params, const PairBatch& batch,
                                       Eigen::Index begin, Eigen::Index end, Shard* sh) const {
  const Eigen::Index n = batch.first.cols();  // the loss is the mean over the whole batch
  const Eigen::Index m = end - begin;
  const nn::Mlp<float>& mlp = net_.mlp();
  net_.Standardise(batch.first.middleCols(begin, m), &sh->x0);
  net_.Standardise(batch.second.middleCols(begin, m), &sh->x1);
  mlp.Forward(params, sh->x0, &sh->cache0);
  mlp.Forward(params, sh->x1, &sh->cache1);
  sh->d0.resize(1, m);
  sh->d1.resize(1, m);
  double loss = 0;
  for (Eigen::Index k = 0; k < m; ++k) {
    const double logit = static_cast<double>(sh->cache0.z.back()(0, k)) - sh->cache1.z.back()(0, k);
    const double y = batch.preference(begin + k);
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
    sh->d0(0, k) = static_cast<float>(d_logit);
    sh->d1(0, k) = static_cast<float>(-d_logit);
  }
  sh->loss = loss;
  sh->grad.setZero(net_.spec().NumParams());
  mlp.Backward(params, sh->d0, &sh->cache0, sh->grad.data());
  mlp.Backward(params, sh->d1, &sh->cache1, sh->grad.data());
}

double RewardModel::LossAndGradient(const float* params, const PairBatch& batch, float* grad) {
  const Eigen::Index n = batch.first.cols();
  const int shards = NumPieces(n, kShardPairs);
  if (static_cast<int>(shards_.size()) < shards) shards_.resize(shards);
  auto task = [&](int s, int) {
    int64_t begin, end;
    PieceRange(n, kShardPairs, s, &begin, &end);
    ShardLossAndGradient(params, batch, begin, end, &shards_[s]);
  };
  ParallelFor(pool_, shards, task);
  // the shards' sums in shard order
  double loss = 0;
  Eigen::Map<nn::VecX<float>> g(grad, net_.spec().NumParams());
  for (int s = 0; s < shards; ++s) {
    loss += shards_[s].loss;
    g += shards_[s].grad;
  }
  return loss;
}

double RewardModel::TrainStep(const PairBatch& batch) {
  grad_.setZero();
  const double loss = LossAndGradient(net_.params().data(), batch, grad_.data());
  adam_.Step(grad_.data(), net_.params().data(), pool_);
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
