// PairSampler: minibatches of comparisons drawn lazily from a ComparisonDataset, never
// materialising the O(M^2 S^2) pairs a cluster ranking implies.
//
// Weighting: every implied comparison is equally likely. A ranking's cluster pair (i > j)
// carries weight |Ci| |Cj| (all of its (a in Ci, b in Cj) pairs), each explicit DRLHP pair
// weight 1; a draw picks an entry by weight (binary search over cumulative sums), then a
// uniform state of each cluster. This is the expectation of training on the whole implied
// comparison set, which is what the paper's conversion specifies. Refresh() after the dataset
// grows. Not thread-safe.
#pragma once

#include <random>
#include <vector>

#include "learner/comparison_dataset.h"
#include "learner/reward_model.h"

namespace clrvis {

class PairSampler {
 public:
  explicit PairSampler(const ComparisonDataset* dataset) : dataset_(dataset) { Refresh(); }

  void Refresh();
  // Total number of comparisons the dataset implies.
  double total_weight() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }

  // Fills `batch` with `size` comparisons (raw states and preferences). Fails on an empty set.
  Status Sample(int size, std::mt19937_64* rng, PairBatch* batch) const;

 private:
  struct Entry {
    int kind;        // 0: cluster pair of a ranking, 1: explicit pair
    size_t a, b, c;  // ranking, higher cluster, lower cluster | set, pair, unused
  };
  const ComparisonDataset* dataset_;
  std::vector<Entry> entries_;
  std::vector<double> cumulative_;
};

}  // namespace clrvis
