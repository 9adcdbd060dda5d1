#include "learner/ppo_update.h"

#include <algorithm>
#include <numeric>

namespace clrvis {

PpoUpdater::PpoUpdater(const ActorCritic<float>* agent, const PpoConfig& config,
                       int64_t num_updates)
    : agent_(agent),
      config_(config),
      num_updates_(num_updates),
      adam_(agent->NumParams(), {config.learning_rate, 0.9, 0.999, config.adam_eps}),
      loss_(agent),
      grad_(agent->NumParams()) {}

void PpoUpdater::Gather(const RolloutBuffer& b, const std::vector<int>& order, int start) {
  const int n = config_.batch_size;
  mb_.obs.resize(b.obs_dim, n);
  mb_.actions.resize(b.act_dim, n);
  for (auto* v : {&mb_.old_logp, &mb_.advantages, &mb_.returns, &mb_.old_values}) v->resize(n);
  for (int k = 0; k < n; ++k) {
    const int i = order[start + k];
    mb_.obs.col(k) = b.obs.col(i);
    mb_.actions.col(k) = b.actions.col(i);
    mb_.old_logp(k) = b.log_probs(i);
    mb_.advantages(k) = b.advantages(i);
    mb_.returns(k) = b.returns(i);
    mb_.old_values(k) = b.values(i);
  }
}

UpdateStats PpoUpdater::Update(int64_t update, const RolloutBuffer& buffer, std::mt19937_64* rng,
                               float* params) {
  UpdateStats stats;
  stats.learning_rate = config_.anneal_lr
                            ? nn::LinearAnneal(config_.learning_rate, update, num_updates_)
                            : config_.learning_rate;
  adam_.set_lr(stats.learning_rate);
  const PpoCoefficients coefs{config_.clip_range, config_.clip_vloss, config_.norm_adv,
                              config_.ent_coef, config_.vf_coef};
  const int size = buffer.size();
  order_.resize(size);
  int minibatches = 0;
  for (int epoch = 0; epoch < config_.n_epochs; ++epoch) {
    std::iota(order_.begin(), order_.end(), 0);
    std::shuffle(order_.begin(), order_.end(), *rng);
    // like CleanRL, a last partial minibatch is dropped only if batch_size does not divide
    for (int start = 0; start + config_.batch_size <= size; start += config_.batch_size) {
      Gather(buffer, order_, start);
      grad_.setZero();
      const LossStats l = loss_.Compute(params, mb_, coefs, grad_.data());
      stats.grad_norm +=
          nn::ClipGradNorm(grad_.data(), static_cast<int>(grad_.size()), config_.max_grad_norm);
      adam_.Step(grad_.data(), params);
      stats.pg_loss += l.pg_loss;
      stats.v_loss += l.v_loss;
      stats.entropy += l.entropy;
      stats.clip_fraction += l.clip_fraction;
      stats.approx_kl = l.approx_kl;
      ++minibatches;
    }
    stats.epochs = epoch + 1;
    if (config_.target_kl > 0 && stats.approx_kl > config_.target_kl) break;
  }
  if (minibatches > 0) {
    for (double* v :
         {&stats.pg_loss, &stats.v_loss, &stats.entropy, &stats.clip_fraction, &stats.grad_norm}) {
      *v /= minibatches;
    }
  }
  stats.explained_variance = ExplainedVariance(buffer.values, buffer.returns);
  return stats;
}

}  // namespace clrvis
