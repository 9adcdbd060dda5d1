#include "labeler/ranking_agreement.h"

#include <algorithm>
#include <vector>

namespace clrvis {

StatusOr<double> OracleAgreement(const ClusterRanking& ranking,
                                 const std::function<double(uint64_t)>& oracle) {
  std::vector<std::vector<double>> rewards;  // each cluster's, sorted
  for (const std::vector<uint64_t>& cluster : ranking.clusters) {
    std::vector<double> r;
    for (uint64_t id : cluster) r.push_back(oracle(id));
    std::sort(r.begin(), r.end());
    rewards.push_back(std::move(r));
  }
  double agree = 0, pairs = 0;
  for (size_t hi = 1; hi < rewards.size(); ++hi) {
    for (size_t lo = 0; lo < hi; ++lo) {
      // for each better-ranked state, the worse-ranked ones below it and equal to it
      for (double b : rewards[hi]) {
        const auto below = std::lower_bound(rewards[lo].begin(), rewards[lo].end(), b);
        const auto upto = std::upper_bound(below, rewards[lo].end(), b);
        agree += static_cast<double>(below - rewards[lo].begin()) +
                 0.5 * static_cast<double>(upto - below);
      }
      pairs += static_cast<double>(rewards[hi].size()) * static_cast<double>(rewards[lo].size());
    }
  }
  if (pairs == 0) return InvalidArgument("the ranking implies no comparison");
  return agree / pairs;
}

}  // namespace clrvis
