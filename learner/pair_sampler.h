// PairSampler: minibatches of comparisons drawn lazily from a ComparisonDataset, never
// materialising the O(M^2 S^2) pairs a cluster ranking implies.
//
// Weighting: every implied comparison is equally likely. A ranking's cluster pair (i > j)
// carries weight |Ci| |Cj| (all of its (a in Ci, b in Cj) pairs), each explicit DRLHP pair
// weight 1; a draw picks an entry by weight (binary search over cumulative sums), then a
// uniform state of each cluster. This is the expectation of training on the whole implied
// comparison set, which is what the paper's conversion specifies. Refresh() after the dataset
// grows. Not thread-safe.
//
// Bootstrap (an ensemble member's view, Christiano et al. 2017): with a bootstrap seed, each
// entry's weight is multiplied by its own Poisson(1) count, drawn from the seed and the entry's
// place in the dataset (SeedOf(seed, "bootstrap", {kind, a, b, c})), so an entry keeps its count
// as the dataset grows: the online bootstrap of the comparisons. Should every count be 0 (a
// dataset of a few entries), the weights are the plain ones.
#pragma once

#include <random>
#include <vector>

#include "learner/comparison_dataset.h"
#include "learner/reward_model.h"

namespace clrvis {

class PairSampler {
 public:
  // bootstrap_seed 0: no bootstrap
  explicit PairSampler(const ComparisonDataset* dataset, uint64_t bootstrap_seed = 0)
      : dataset_(dataset), bootstrap_seed_(bootstrap_seed) {
    Refresh();
  }

  void Refresh();
  // Total number of comparisons the dataset implies.
  double total_weight() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  // Each entry's weight (rankings' cluster pairs, then explicit pairs, in the dataset's order).
  std::vector<double> EntryWeights() const;

  // Fills `batch` with `size` comparisons (raw states and preferences). Fails on an empty set.
  Status Sample(int size, std::mt19937_64* rng, PairBatch* batch) const;

 private:
  struct Entry {
    int kind;        // 0: cluster pair of a ranking, 1: explicit pair
    size_t a, b, c;  // ranking, higher cluster, lower cluster | set, pair, unused
  };
  const ComparisonDataset* dataset_;
  uint64_t bootstrap_seed_;
  std::vector<Entry> entries_;
  std::vector<double> cumulative_;
};

}  // namespace clrvis
