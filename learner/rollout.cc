#include "learner/rollout.h"

#include <limits>

namespace clrvis {

void RolloutBuffer::Resize(int steps, int envs, int obs_size, int act_size) {
  n_steps = steps;
  n_envs = envs;
  obs_dim = obs_size;
  act_dim = act_size;
  const int n = size();
  obs.resize(obs_dim, n);
  actions.resize(act_dim, n);
  for (auto* v : {&log_probs, &values, &rewards, &next_values, &advantages, &returns}) {
    v->setZero(n);
  }
  terminated.assign(n, 0);
  truncated.assign(n, 0);
}

void ComputeGae(double gamma, double lambda, RolloutBuffer* b) {
  for (int e = 0; e < b->n_envs; ++e) {
    double next_advantage = 0.0;
    for (int t = b->n_steps - 1; t >= 0; --t) {
      const int i = t * b->n_envs + e;
      const bool terminal = b->terminated[i] != 0;
      const bool done = terminal || b->truncated[i] != 0;
      const double bootstrap = terminal ? 0.0 : gamma * b->next_values(i);
      const double delta = b->rewards(i) + bootstrap - b->values(i);
      // the advantage chain stops at an episode end and at the end of the rollout
      const double carried = (done || t == b->n_steps - 1) ? 0.0 : next_advantage;
      next_advantage = delta + gamma * lambda * carried;
      b->advantages(i) = static_cast<float>(next_advantage);
      b->returns(i) = static_cast<float>(next_advantage + b->values(i));
    }
  }
}

double ExplainedVariance(const nn::VecX<float>& values, const nn::VecX<float>& returns) {
  const Eigen::ArrayXd r = returns.cast<double>().array();
  const Eigen::ArrayXd diff = r - values.cast<double>().array();
  const double var_r = (r - r.mean()).square().mean();
  if (var_r == 0) return std::numeric_limits<double>::quiet_NaN();
  return 1.0 - (diff - diff.mean()).square().mean() / var_r;
}

}  // namespace clrvis
