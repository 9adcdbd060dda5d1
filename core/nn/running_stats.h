// Running statistics for PPO's input and reward scaling, as Gym's NormalizeObservation /
// NormalizeReward and SB3's VecNormalize compute them (parallel-variance update, count starting
// at 1e-4, epsilon 1e-8 under the square root, clipping at +-10).
//
// ObsNormalizer statistics travel with the policy weights (PolicyWeights.obs_norm) and are in
// checkpoints: a policy is only meaningful with the statistics it was trained under. Plain
// values; not thread-safe.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace clrvis {

struct RunningMeanStd {
  explicit RunningMeanStd(int dim = 1)
      : mean(Eigen::VectorXd::Zero(dim)), var(Eigen::VectorXd::Ones(dim)) {}
  Eigen::VectorXd mean;
  Eigen::VectorXd var;
  double count = 1e-4;

  // one observation (dim values)
  void Update(const double* x);
  // a batch given by its own mean, variance and count
  void UpdateFromMoments(const Eigen::VectorXd& batch_mean, const Eigen::VectorXd& batch_var,
                         double batch_count);
};

class ObsNormalizer {
 public:
  ObsNormalizer(int dim, double clip = 10.0, double epsilon = 1e-8)
      : rms_(dim), clip_(clip), epsilon_(epsilon) {}

  void Update(const double* obs) { rms_.Update(obs); }
  // out[dim] = clip((obs - mean) / sqrt(var + eps), -clip, clip)
  template <typename S>
  void Normalize(const double* obs, S* out) const {
    for (Eigen::Index i = 0; i < rms_.mean.size(); ++i) {
      const double z = (obs[i] - rms_.mean(i)) / std::sqrt(rms_.var(i) + epsilon_);
      out[i] = static_cast<S>(std::min(clip_, std::max(-clip_, z)));
    }
  }

  RunningMeanStd& stats() { return rms_; }
  const RunningMeanStd& stats() const { return rms_; }
  double clip() const { return clip_; }

 private:
  RunningMeanStd rms_;
  double clip_;
  double epsilon_;
};

// Scales rewards by the running std of the discounted return, one return per environment.
class RewardScaler {
 public:
  RewardScaler(int num_envs, double gamma, double clip = 10.0, double epsilon = 1e-8)
      : rms_(1), returns_(num_envs, 0.0), gamma_(gamma), clip_(clip), epsilon_(epsilon) {}

  // updates env's discounted return with `reward` and returns the scaled, clipped reward;
  // `done` ends that env's return after this step.
  double Scale(int env, double reward, bool done);

  RunningMeanStd& stats() { return rms_; }
  const RunningMeanStd& stats() const { return rms_; }
  std::vector<double>& returns() { return returns_; }
  const std::vector<double>& returns() const { return returns_; }

 private:
  RunningMeanStd rms_;
  std::vector<double> returns_;
  double gamma_, clip_, epsilon_;
};

}  // namespace clrvis
