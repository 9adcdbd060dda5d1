// Diagonal Gaussian with a state-independent log standard deviation: the PPO policy head.
// log_prob(a) = sum_j -0.5 ((a_j - mu_j) / sigma_j)^2 - log sigma_j - 0.5 log(2 pi)
// entropy     = sum_j 0.5 + 0.5 log(2 pi) + log sigma_j   (the same for every state)
// Columns are samples. Pure functions; thread-safe.
#pragma once

#include <cmath>
#include <random>

#include "core/nn/mlp.h"

namespace clrvis::nn {

inline constexpr double kHalfLog2Pi = 0.91893853320467274178;  // 0.5 * log(2 pi)

// logp[B] of actions (act x B) under N(mean, exp(log_std)). No allocation once logp is sized.
template <typename S, typename LogStd>
void GaussianLogProb(const MatX<S>& mean, const LogStd& log_std, const MatX<S>& actions,
                     VecX<S>* logp) {
  const S constant = -log_std.sum() - static_cast<S>(kHalfLog2Pi * log_std.size());
  logp->resize(mean.cols());
  for (Eigen::Index b = 0; b < mean.cols(); ++b) {
    S sum = 0;
    for (Eigen::Index j = 0; j < mean.rows(); ++j) {
      const S z = (actions(j, b) - mean(j, b)) * std::exp(-log_std(j));
      sum += z * z;
    }
    (*logp)(b) = S(-0.5) * sum + constant;
  }
}

// Given dL/dlogp[B], writes dL/dmean (act x B) and adds dL/dlog_std to d_log_std[act].
// d_logp_d_mean = (a - mu) / sigma^2, d_logp_d_log_std = ((a - mu) / sigma)^2 - 1
template <typename S, typename LogStd>
void GaussianLogProbBackward(const MatX<S>& mean, const LogStd& log_std, const MatX<S>& actions,
                             const VecX<S>& d_logp, MatX<S>* d_mean, VecX<S>* d_log_std) {
  d_mean->resize(mean.rows(), mean.cols());
  for (Eigen::Index j = 0; j < mean.rows(); ++j) {
    const S inv_var = std::exp(S(-2) * log_std(j));
    S d_std = 0;
    for (Eigen::Index b = 0; b < mean.cols(); ++b) {
      const S diff = actions(j, b) - mean(j, b);
      (*d_mean)(j, b) = d_logp(b) * diff * inv_var;
      d_std += d_logp(b) * (diff * diff * inv_var - S(1));
    }
    (*d_log_std)(j) += d_std;
  }
}

template <typename LogStd>
typename LogStd::Scalar GaussianEntropy(const LogStd& log_std) {
  using S = typename LogStd::Scalar;
  return static_cast<S>((0.5 + kHalfLog2Pi) * log_std.size()) + log_std.sum();
}

// actions = mean + exp(log_std) * N(0, 1), column by column, in a fixed order, from `rng` (any
// uniform random bit generator; the normals of one call are drawn by one distribution).
template <typename S, typename LogStd, typename Rng>
void GaussianSample(const MatX<S>& mean, const LogStd& log_std, Rng* rng, MatX<S>* actions) {
  std::normal_distribution<double> normal(0.0, 1.0);
  actions->resize(mean.rows(), mean.cols());
  for (Eigen::Index b = 0; b < mean.cols(); ++b) {
    for (Eigen::Index j = 0; j < mean.rows(); ++j) {
      (*actions)(j, b) = mean(j, b) + std::exp(log_std(j)) * static_cast<S>(normal(*rng));
    }
  }
}

}  // namespace clrvis::nn
