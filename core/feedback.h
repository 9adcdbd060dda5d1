// The feedback a labeler gives, as plain values shared by labelers and the learner:
//   ClusterRanking  M clusters of state ids, ordered by increasing reward (the paper's
//                   CLRVis feedback; every state of a higher cluster beats every state of a
//                   lower one)
//   Comparisons     single-state pairs with P(first > second) (the DRLHP baseline)
// with the human seconds each cost. Conversions to and from the DDS messages live in
// core/dds/feedback_msg.h. Plain data; thread-compatible.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

struct ClusterRanking {
  uint32_t round = 0;
  std::string labeler_id;
  std::string labeler_kind;                     // "simulated" | "human"
  std::vector<std::vector<uint64_t>> clusters;  // lowest reward first
  double human_seconds = 0;

  // At least two non-empty clusters, no state in two clusters (or twice in one), finite
  // non-negative seconds. Says which cluster and which id is wrong.
  Status Validate() const;
  // Number of (better, worse) state pairs the ranking implies: sum over i > j of |Ci| |Cj|.
  int64_t NumImpliedComparisons() const;
};

struct Comparison {
  uint64_t first = 0;
  uint64_t second = 0;
  float preference = 0.5f;  // P(first > second): 1, 0, or 0.5 for "equally good"
};

struct ComparisonSet {
  uint32_t round = 0;
  std::string labeler_id;
  std::vector<Comparison> pairs;
  double human_seconds = 0;

  // At least one pair, distinct states in each pair, preference in [0, 1].
  Status Validate() const;
};

}  // namespace clrvis
