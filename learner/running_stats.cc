#include "learner/running_stats.h"

#include <algorithm>
#include <cmath>

namespace clrvis {

void RunningMeanStd::UpdateFromMoments(const Eigen::VectorXd& batch_mean,
                                       const Eigen::VectorXd& batch_var, double batch_count) {
  const Eigen::VectorXd delta = batch_mean - mean;
  const double total = count + batch_count;
  const Eigen::VectorXd m_a = var * count;
  const Eigen::VectorXd m_b = batch_var * batch_count;
  const Eigen::VectorXd m2 = m_a + m_b + delta.cwiseProduct(delta) * count * batch_count / total;
  mean += delta * batch_count / total;
  var = m2 / total;
  count = total;
}

void RunningMeanStd::Update(const double* x) {
  const Eigen::Map<const Eigen::VectorXd> v(x, mean.size());
  UpdateFromMoments(v, Eigen::VectorXd::Zero(mean.size()), 1.0);
}

double RewardScaler::Scale(int env, double reward, bool done) {
  returns_[env] = returns_[env] * gamma_ + reward;
  rms_.Update(&returns_[env]);
  const double scaled = reward / std::sqrt(rms_.var(0) + epsilon_);
  if (done) returns_[env] = 0.0;
  return std::min(clip_, std::max(-clip_, scaled));
}

}  // namespace clrvis
