#include "embedder/map_quality.h"

#include <algorithm>
#include <utility>

namespace clrvis {

MapRewardGap NeighbourRewardGap(const Eigen::MatrixXd& xy, const std::vector<double>& reward,
                                int k) {
  MapRewardGap gap;
  const Eigen::Index n = xy.rows();
  if (k < 1 || xy.cols() != 2 || static_cast<Eigen::Index>(reward.size()) != n || n < k + 1) {
    return gap;
  }
  // each state's k nearest others (ties by index)
  double neighbours = 0;
  std::vector<std::pair<double, Eigen::Index>> d;
  d.reserve(static_cast<size_t>(n - 1));
  for (Eigen::Index i = 0; i < n; ++i) {
    d.clear();
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j != i) d.emplace_back((xy.row(i) - xy.row(j)).squaredNorm(), j);
    }
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    for (int m = 0; m < k; ++m) neighbours += std::abs(reward[i] - reward[d[m].second]);
  }
  gap.neighbours = neighbours / (static_cast<double>(n) * k);
  // all pairs: with the rewards sorted, sum_{i<j} (r_j - r_i) = sum_j r_j (2 j - n + 1)
  std::vector<double> sorted = reward;
  std::sort(sorted.begin(), sorted.end());
  double pairs = 0;
  for (Eigen::Index j = 0; j < n; ++j) pairs += sorted[j] * (2.0 * j - (n - 1));
  gap.all_pairs = pairs / (0.5 * static_cast<double>(n) * (n - 1));
  gap.ratio = gap.all_pairs > 0 ? gap.neighbours / gap.all_pairs : NAN;
  return gap;
}

}  // namespace clrvis
