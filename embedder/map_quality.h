// How well a map puts states of similar reward next to each other: the number beside the
// t-SNE progression. For each state, the mean |r_i - r_j| over its k nearest other states on
// the map, averaged over the states (the neighbour reward gap, bench/embedder_bench's
// measure); the mean over all pairs of states (what a map with no structure would give); and
// their ratio (0: every state's neighbours have its reward; about 1: no better than placing
// the states at random). Exact, O(N^2) distances; deterministic (ties by index).
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace clrvis {

struct MapRewardGap {
  double neighbours = NAN, all_pairs = NAN, ratio = NAN;
};

// xy: N x 2, reward: N values; NaNs for N < k + 1 or mismatched sizes.
MapRewardGap NeighbourRewardGap(const Eigen::MatrixXd& xy, const std::vector<double>& reward,
                                int k = 10);

}  // namespace clrvis
