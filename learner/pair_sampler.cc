#include "learner/pair_sampler.h"

#include <algorithm>

#include "core/random.h"

namespace clrvis {

void PairSampler::Refresh() {
  entries_.clear();
  std::vector<double> weights;
  const auto& rankings = dataset_->rankings();
  for (size_t r = 0; r < rankings.size(); ++r) {
    const auto& clusters = rankings[r].clusters;
    for (size_t hi = 1; hi < clusters.size(); ++hi) {
      for (size_t lo = 0; lo < hi; ++lo) {
        weights.push_back(static_cast<double>(clusters[hi].size()) * clusters[lo].size());
        entries_.push_back({0, r, hi, lo});
      }
    }
  }
  const auto& sets = dataset_->comparison_sets();
  for (size_t s = 0; s < sets.size(); ++s) {
    for (size_t p = 0; p < sets[s].pairs.size(); ++p) {
      weights.push_back(1.0);
      entries_.push_back({1, s, p, 0});
    }
  }
  std::vector<double> counts(weights.size(), 1.0);
  if (bootstrap_seed_ != 0) {
    bool any = false;
    for (size_t e = 0; e < entries_.size(); ++e) {
      const Entry& entry = entries_[e];
      std::mt19937_64 rng(SeedOf(bootstrap_seed_, "bootstrap",
                                 {static_cast<uint64_t>(entry.kind), entry.a, entry.b, entry.c}));
      counts[e] = std::poisson_distribution<int>(1.0)(rng);
      any = any || counts[e] > 0;
    }
    if (!any) counts.assign(weights.size(), 1.0);
  }
  cumulative_.clear();
  double total = 0;
  for (size_t e = 0; e < weights.size(); ++e) {
    total += weights[e] * counts[e];
    cumulative_.push_back(total);
  }
}

std::vector<double> PairSampler::EntryWeights() const {
  std::vector<double> w(cumulative_.size());
  for (size_t e = 0; e < w.size(); ++e) w[e] = cumulative_[e] - (e > 0 ? cumulative_[e - 1] : 0);
  return w;
}

Status PairSampler::Sample(int size, std::mt19937_64* rng, PairBatch* batch) const {
  if (entries_.empty()) return FailedPrecondition("no comparisons to sample from");
  const int d = dataset_->obs_dim();
  batch->first.resize(d, size);
  batch->second.resize(d, size);
  batch->preference.resize(size);
  std::uniform_real_distribution<double> u(0.0, total_weight());
  for (int k = 0; k < size; ++k) {
    const double x = u(*rng);
    size_t e = static_cast<size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), x) -
                                   cumulative_.begin());
    e = std::min(e, entries_.size() - 1);
    const Entry& entry = entries_[e];
    uint64_t first = 0, second = 0;
    float preference = 1.f;
    if (entry.kind == 0) {
      const auto& clusters = dataset_->rankings()[entry.a].clusters;
      const auto& hi = clusters[entry.b];
      const auto& lo = clusters[entry.c];
      first = hi[std::uniform_int_distribution<size_t>(0, hi.size() - 1)(*rng)];
      second = lo[std::uniform_int_distribution<size_t>(0, lo.size() - 1)(*rng)];
    } else {
      const Comparison& p = dataset_->comparison_sets()[entry.a].pairs[entry.b];
      first = p.first;
      second = p.second;
      preference = p.preference;
    }
    const double* s0 = dataset_->State(first);
    const double* s1 = dataset_->State(second);
    for (int i = 0; i < d; ++i) {
      batch->first(i, k) = static_cast<float>(s0[i]);
      batch->second(i, k) = static_cast<float>(s1[i]);
    }
    batch->preference(k) = preference;
  }
  return Status::Ok();
}

}  // namespace clrvis
