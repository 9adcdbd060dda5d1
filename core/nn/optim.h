// Optimisation over flat parameter vectors: Adam exactly as torch.optim.Adam (eps a parameter,
// bias correction, one step counter for all parameters), global gradient-norm clipping across
// every parameter (torch.nn.utils.clip_grad_norm_), orthogonal initialisation with per-layer
// gains (torch.nn.init.orthogonal_), and linear learning-rate annealing. Not thread-safe.
#pragma once

#include <cstdint>
#include <random>

#include "core/nn/mlp.h"

namespace clrvis {
class ThreadPool;
}

namespace clrvis::nn {

template <typename S>
class Adam {
 public:
  struct Options {
    double lr = 3e-4;
    double beta1 = 0.9;
    double beta2 = 0.999;
    double eps = 1e-8;  // CleanRL's PPO uses 1e-5
  };
  Adam(int num_params, Options options);

  // params -= Adam(grad); advances the step counter once. With a pool, fixed pieces of the
  // vector are updated in parallel (each element's arithmetic is the same: the same bits).
  void Step(const S* grad, S* params, ThreadPool* pool = nullptr);
  void set_lr(double lr) { options_.lr = lr; }
  double lr() const { return options_.lr; }

  // state, for checkpoints: moments and the step counter
  VecX<S>& m() { return m_; }
  VecX<S>& v() { return v_; }
  int64_t& step() { return step_; }
  const VecX<S>& m() const { return m_; }
  const VecX<S>& v() const { return v_; }
  int64_t step() const { return step_; }
  const Options& options() const { return options_; }

 private:
  Options options_;
  VecX<S> m_, v_;
  int64_t step_ = 0;
};

// Scales grad[n] so its global L2 norm is at most max_norm; returns the norm before clipping.
template <typename S>
double ClipGradNorm(S* grad, int n, double max_norm);

// Orthogonal init of every weight matrix of `spec` in params (gains[l] for layer l; a single
// gain repeats), biases to zero. Uses normal draws from `rng`, so it is seeded.
template <typename S>
void OrthogonalInit(const MlpSpec& spec, const std::vector<double>& gains, std::mt19937_64* rng,
                    S* params);

// lr * (1 - done_fraction), CleanRL's annealing: frac = 1 - (update - 1) / num_updates.
inline double LinearAnneal(double lr, int64_t update, int64_t num_updates) {
  const double frac = 1.0 - static_cast<double>(update - 1) / static_cast<double>(num_updates);
  return frac * lr;
}

}  // namespace clrvis::nn
