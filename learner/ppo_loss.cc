#include "learner/ppo_loss.h"

#include <algorithm>
#include <cmath>

namespace clrvis {

template <typename S>
LossStats PpoLoss<S>::Compute(const S* params, const Minibatch<S>& mb, const PpoCoefficients& c,
                              S* grad) {
  const ActorCritic<S>& agent = *agent_;
  const Eigen::Index batch = mb.obs.cols();
  const double inv_b = 1.0 / static_cast<double>(batch);
  const auto log_std = agent.LogStd(params);
  LossStats stats;

  // policy: log-probabilities of the taken actions under the current parameters
  agent.actor().Forward(params, mb.obs, &actor_cache_);
  const nn::MatX<S>& mean = actor_cache_.z.back();
  nn::GaussianLogProb(mean, log_std, mb.actions, &logp_);

  // advantages, normalised per minibatch with torch's unbiased std
  adv_ = mb.advantages;
  if (c.norm_adv && batch > 1) {
    const S m = adv_.mean();
    const S sd = std::sqrt((adv_.array() - m).square().sum() / static_cast<S>(batch - 1));
    adv_ = (adv_.array() - m) / (sd + S(1e-8));
  }

  // clipped surrogate; d_loss_d_logp = d_loss_d_ratio * ratio
  d_logp_.resize(batch);
  const double lo = 1.0 - c.clip_range, hi = 1.0 + c.clip_range;
  for (Eigen::Index b = 0; b < batch; ++b) {
    const double log_ratio = static_cast<double>(logp_(b) - mb.old_logp(b));
    const double ratio = std::exp(log_ratio);
    const double a = adv_(b);
    const double unclipped = -a * ratio;
    const double clipped = -a * std::clamp(ratio, lo, hi);
    stats.pg_loss += std::max(unclipped, clipped) * inv_b;
    stats.approx_kl += ((ratio - 1.0) - log_ratio) * inv_b;
    if (std::abs(ratio - 1.0) > c.clip_range) stats.clip_fraction += inv_b;
    // the gradient flows through the larger term; the clipped one is flat outside [lo, hi]
    const bool through_ratio = unclipped >= clipped || (ratio > lo && ratio < hi);
    const double d_loss_d_ratio = through_ratio ? -a * inv_b : 0.0;
    d_logp_(b) = static_cast<S>(d_loss_d_ratio * ratio);
  }
  d_log_std_.setZero(agent.act_dim());
  nn::GaussianLogProbBackward(mean, log_std, mb.actions, d_logp_, &d_mean_, &d_log_std_);
  agent.actor().Backward(params, d_mean_, &actor_cache_, grad);

  // entropy bonus: state-independent, d_entropy_d_log_std = 1
  stats.entropy = static_cast<double>(nn::GaussianEntropy(log_std));
  d_log_std_.array() -= static_cast<S>(c.ent_coef);
  Eigen::Map<nn::VecX<S>>(grad + agent.LogStdOffset(), agent.act_dim()) += d_log_std_;

  // value loss, optionally clipped around the rollout's values
  const S* critic = params + agent.CriticOffset();
  agent.critic().Forward(critic, mb.obs, &critic_cache_);
  const nn::MatX<S>& v = critic_cache_.z.back();
  d_value_.resize(batch);
  for (Eigen::Index b = 0; b < batch; ++b) {
    const double value = v(0, b), ret = mb.returns(b), old = mb.old_values(b);
    const double err = value - ret;
    double d = err;  // d(0.5 err^2)/dv
    double term = 0.5 * err * err;
    if (c.clip_vloss) {
      const double delta = value - old;
      const double clipped_v = old + std::clamp(delta, -c.clip_range, c.clip_range);
      const double clipped_err = clipped_v - ret;
      const double clipped_term = 0.5 * clipped_err * clipped_err;
      if (clipped_term > term) {
        term = clipped_term;
        d = std::abs(delta) < c.clip_range ? clipped_err : 0.0;
      }
    }
    stats.v_loss += term * inv_b;
    d_value_(b) = static_cast<S>(c.vf_coef * d * inv_b);
  }
  d_value_row_ = d_value_.transpose();
  agent.critic().Backward(critic, d_value_row_, &critic_cache_, grad + agent.CriticOffset());

  stats.loss = stats.pg_loss - c.ent_coef * stats.entropy + c.vf_coef * stats.v_loss;
  return stats;
}

template class PpoLoss<float>;
template class PpoLoss<double>;

}  // namespace clrvis
