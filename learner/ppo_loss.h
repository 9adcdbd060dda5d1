// PpoLoss<S>: CleanRL's PPO loss on one minibatch, with its gradient by hand.
//
//   ratio    = exp(logp(a | s) - old_logp)
//   pg_loss  = mean(max(-A ratio, -A clip(ratio, 1 - eps, 1 + eps)))    (A normalised per
//              minibatch when norm_adv)
//   v_loss   = 0.5 mean((v - R)^2), or with clip_vloss
//              0.5 mean(max((v - R)^2, (old_v + clip(v - old_v, -eps, eps) - R)^2))
//   loss     = pg_loss - ent_coef * entropy + vf_coef * v_loss
//
// Diagnostics as CleanRL logs them: approx_kl = mean((ratio - 1) - log ratio), clip fraction.
// A PpoLoss holds only workspaces: one per thread.
#pragma once

#include "learner/actor_critic.h"

namespace clrvis {

template <typename S>
struct Minibatch {
  nn::MatX<S> obs;         // obs_dim x B, normalised
  nn::MatX<S> actions;     // act_dim x B, unclipped as sampled
  nn::VecX<S> old_logp;    // B
  nn::VecX<S> advantages;  // B
  nn::VecX<S> returns;     // B
  nn::VecX<S> old_values;  // B
};

struct PpoCoefficients {
  double clip_range = 0.2;
  bool clip_vloss = false;
  bool norm_adv = true;
  double ent_coef = 0.0;
  double vf_coef = 0.5;
};

struct LossStats {
  double loss = 0, pg_loss = 0, v_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
};

template <typename S>
class PpoLoss {
 public:
  explicit PpoLoss(const ActorCritic<S>* agent) : agent_(agent) {}

  // Adds dloss/dparams to grad[NumParams] and returns the loss and its diagnostics.
  LossStats Compute(const S* params, const Minibatch<S>& mb, const PpoCoefficients& c, S* grad);

 private:
  const ActorCritic<S>* agent_;
  nn::MlpCache<S> actor_cache_, critic_cache_;
  nn::VecX<S> logp_, d_logp_, adv_, d_value_, d_log_std_;
  nn::MatX<S> d_mean_, d_value_row_;
};

}  // namespace clrvis
