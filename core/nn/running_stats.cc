#include "core/nn/running_stats.h"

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

// UpdateFromMoments with a batch of one (variance 0), element by element: no allocation
void RunningMeanStd::Update(const double* x) {
  const double total = count + 1.0;
  for (Eigen::Index i = 0; i < mean.size(); ++i) {
    const double delta = x[i] - mean(i);
    const double m2 = var(i) * count + delta * delta * count / total;
    mean(i) += delta / total;
    var(i) = m2 / total;
  }
  count = total;
}

double RewardScaler::Scale(int env, double reward, bool done) {
  returns_[env] = returns_[env] * gamma_ + reward;
  rms_.Update(&returns_[env]);
  const double scaled = reward / std::sqrt(rms_.var(0) + epsilon_);
  if (done) returns_[env] = 0.0;
  return std::min(clip_, std::max(-clip_, scaled));
}

}  // namespace clrvis
