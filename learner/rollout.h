// RolloutBuffer: one PPO rollout of n_steps x n_envs transitions (index t * n_envs + e),
// and GAE over it with bootstrapping on time-limit truncation.
//
// next_values[i] is V(s') of the state transition i reached: the value of the next step's
// observation inside an episode, of the final observation at a truncation (the episode was
// cut, not ended, so its future still counts), and unused at a termination. Plain data.
#pragma once

#include <cstdint>
#include <vector>

#include "core/nn/mlp.h"

namespace clrvis {

struct RolloutBuffer {
  int n_steps = 0, n_envs = 0, obs_dim = 0, act_dim = 0;
  nn::MatX<float> obs;      // obs_dim x size, normalised, what the policy saw
  nn::MatX<float> actions;  // act_dim x size, unclipped
  nn::VecX<float> log_probs, values, rewards, next_values;
  std::vector<uint8_t> terminated, truncated;
  nn::VecX<float> advantages, returns;

  int size() const { return n_steps * n_envs; }
  void Resize(int steps, int envs, int obs_size, int act_size);
};

// advantages and returns from rewards, values, next_values and the episode ends.
//   delta_t = r_t + gamma * (1 - terminated_t) * V(s'_t) - V(s_t)
//   A_t     = delta_t + gamma * lambda * (1 - done_t) * A_{t+1},  done = terminated | truncated
//   R_t     = A_t + V(s_t)
void ComputeGae(double gamma, double lambda, RolloutBuffer* buffer);

// 1 - Var(returns - values) / Var(returns), CleanRL's explained variance (NaN if Var is 0).
double ExplainedVariance(const nn::VecX<float>& values, const nn::VecX<float>& returns);

}  // namespace clrvis
