// Ward agglomerative clustering of points (any dimension; the labeler uses the 2-D map), by the
// nearest-neighbour chain: O(n^2) time, O(n) memory (cluster centroids and sizes; the Ward
// distance of two clusters is sqrt(2 |A||B| / (|A| + |B|)) |c_A - c_B|, which is what scipy's
// `ward` and sklearn's AgglomerativeClustering(linkage="ward") report as merge heights).
// Merges are returned sorted by height (ties in chain order), as scipy's linkage matrix.
// Deterministic: ties go to the lowest cluster index. Pure functions.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "core/status.h"

namespace clrvis {

struct WardMerge {
  int a = 0, b = 0;   // cluster ids merged (0..n-1 points, n.. earlier merges, as scipy)
  double height = 0;  // Ward distance
  int size = 0;       // points in the merged cluster
};

// points: n x d. Returns the n - 1 merges.
StatusOr<std::vector<WardMerge>> WardLinkage(const Eigen::MatrixXd& points);

// Labels 0..k-1 of the k clusters left after the first n - k merges. Labels are numbered in
// order of each cluster's smallest point index.
std::vector<int> CutTree(const std::vector<WardMerge>& merges, int n, int k);

}  // namespace clrvis
