// ActorCritic<S>: CleanRL's continuous-action agent: separate actor and critic MLPs, a Gaussian
// policy with a state-independent log_std. One flat parameter vector, laid out
//   [ actor MLP | log_std (act_dim) | critic MLP ]
// so the policy part (what actors need and what PolicyWeights carries) is a prefix.
// Immutable after construction; thread-safe to share. Workspaces are the caller's.
#pragma once

#include <random>
#include <vector>

#include "core/nn/gaussian.h"
#include "core/nn/mlp.h"
#include "core/nn/optim.h"

namespace clrvis {

template <typename S>
class ActorCritic {
 public:
  ActorCritic(int obs_dim, int act_dim, const std::vector<int>& hidden, nn::Activation activation)
      : actor_(nn::MlpSpec{obs_dim, hidden, act_dim, activation}),
        critic_(nn::MlpSpec{obs_dim, hidden, 1, activation}),
        act_dim_(act_dim) {}

  int obs_dim() const { return actor_.spec().input; }
  int act_dim() const { return act_dim_; }
  int NumPolicyParams() const { return actor_.spec().NumParams() + act_dim_; }
  int NumParams() const { return NumPolicyParams() + critic_.spec().NumParams(); }
  int LogStdOffset() const { return actor_.spec().NumParams(); }
  int CriticOffset() const { return NumPolicyParams(); }

  // CleanRL's init: orthogonal, gain sqrt(2) on hidden layers, 0.01 on the policy head, 1 on
  // the value head; zero biases; log_std = log_std_init.
  void Init(double log_std_init, std::mt19937_64* rng, S* params) const {
    const double hidden_gain = std::sqrt(2.0);
    const size_t layers = static_cast<size_t>(actor_.spec().num_layers());
    std::vector<double> actor_gains(layers, hidden_gain), critic_gains(layers, hidden_gain);
    actor_gains[layers - 1] = 0.01;  // policy head
    critic_gains[layers - 1] = 1.0;  // value head
    nn::OrthogonalInit(actor_.spec(), actor_gains, rng, params);
    for (int j = 0; j < act_dim_; ++j) params[LogStdOffset() + j] = static_cast<S>(log_std_init);
    nn::OrthogonalInit(critic_.spec(), critic_gains, rng, params + CriticOffset());
  }

  const nn::Mlp<S>& actor() const { return actor_; }
  const nn::Mlp<S>& critic() const { return critic_; }
  Eigen::Map<const nn::VecX<S>> LogStd(const S* params) const {
    return Eigen::Map<const nn::VecX<S>>(params + LogStdOffset(), act_dim_);
  }

 private:
  nn::Mlp<S> actor_;
  nn::Mlp<S> critic_;
  int act_dim_;
};

}  // namespace clrvis
