// RewardSource: where PPO's training reward comes from. PPO sees only this interface: the
// oracle reward (for the oracle baseline) and the learned reward model (reward-learning runs)
// are interchangeable, and nothing in the training path can reach the oracle otherwise.
#pragma once

#include <Eigen/Dense>

#include "core/task_spec.h"

namespace clrvis {

class RewardSource {
 public:
  virtual ~RewardSource() = default;
  // rewards[i] = r(next_obs column i); next_obs is obs_dim x n, raw (unnormalised).
  virtual void Rewards(const Eigen::MatrixXd& next_obs, Eigen::VectorXd* rewards) = 0;
  virtual const char* name() const = 0;
};

// The paper's ground-truth reward of the environment (core/task_spec.h).
class OracleRewardSource : public RewardSource {
 public:
  explicit OracleRewardSource(const TaskSpec* spec) : spec_(spec) {}
  void Rewards(const Eigen::MatrixXd& next_obs, Eigen::VectorXd* rewards) override {
    rewards->resize(next_obs.cols());
    for (Eigen::Index i = 0; i < next_obs.cols(); ++i) {
      (*rewards)(i) = spec_->oracle_reward(next_obs.col(i).data());
    }
  }
  const char* name() const override { return "oracle"; }

 private:
  const TaskSpec* spec_;
};

}  // namespace clrvis
