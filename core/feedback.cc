#include "core/feedback.h"

#include <cmath>
#include <unordered_map>

namespace clrvis {

Status ClusterRanking::Validate() const {
  const std::string what = "ranking of round " + std::to_string(round);
  if (clusters.size() < 2) {
    return InvalidArgument(what + " has " + std::to_string(clusters.size()) +
                           " cluster(s); a ranking needs at least two");
  }
  std::unordered_map<uint64_t, size_t> seen;
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (clusters[c].empty()) {
      return InvalidArgument(what + ": cluster " + std::to_string(c + 1) + " is empty");
    }
    for (uint64_t id : clusters[c]) {
      auto [it, fresh] = seen.emplace(id, c);
      if (!fresh) {
        return InvalidArgument(
            what + ": state " + std::to_string(id) + " is in cluster " +
            std::to_string(it->second + 1) +
            (it->second == c ? " twice" : " and in cluster " + std::to_string(c + 1)));
      }
    }
  }
  if (!std::isfinite(human_seconds) || human_seconds < 0) {
    return InvalidArgument(what + ": human seconds must be finite and >= 0");
  }
  return Status::Ok();
}

int64_t ClusterRanking::NumImpliedComparisons() const {
  int64_t below = 0, total = 0;
  for (const auto& cluster : clusters) {
    total += static_cast<int64_t>(cluster.size()) * below;
    below += static_cast<int64_t>(cluster.size());
  }
  return total;
}

Status ComparisonSet::Validate() const {
  const std::string what = "comparisons of round " + std::to_string(round);
  if (pairs.empty()) return InvalidArgument(what + " hold no pair");
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Comparison& p = pairs[i];
    if (p.first == p.second) {
      return InvalidArgument(what + ": pair " + std::to_string(i) + " compares state " +
                             std::to_string(p.first) + " with itself");
    }
    if (!(p.preference >= 0.f && p.preference <= 1.f)) {
      return InvalidArgument(what + ": pair " + std::to_string(i) +
                             " has a preference outside [0, 1]");
    }
  }
  if (!std::isfinite(human_seconds) || human_seconds < 0) {
    return InvalidArgument(what + ": human seconds must be finite and >= 0");
  }
  return Status::Ok();
}

}  // namespace clrvis
