#include "labeler/ward.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace clrvis {

StatusOr<std::vector<WardMerge>> WardLinkage(const Eigen::MatrixXd& points) {
  const int n = static_cast<int>(points.rows());
  const int d = static_cast<int>(points.cols());
  if (n < 2) return InvalidArgument("Ward clustering needs at least 2 points");
  if (!points.allFinite()) return InvalidArgument("Ward clustering input has NaN or infinities");
  // active clusters: centroid (row-major, contiguous per cluster), size, id in scipy numbering
  std::vector<double> centroid(static_cast<size_t>(n) * d);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) centroid[static_cast<size_t>(i) * d + k] = points(i, k);
  std::vector<int> size(n, 1), id(n), slot_of_chain;
  std::iota(id.begin(), id.end(), 0);
  std::vector<char> alive(n, 1);
  auto ward = [&](int a, int b) {
    double sq = 0;
    for (int k = 0; k < d; ++k) {
      const double diff = centroid[static_cast<size_t>(a) * d + k] - centroid[static_cast<size_t>(b) * d + k];
      sq += diff * diff;
    }
    const double na = size[a], nb = size[b];
    return std::sqrt(2.0 * na * nb / (na + nb) * sq);
  };
  std::vector<WardMerge> merges;
  merges.reserve(n - 1);
  std::vector<int> chain;
  int next_id = n, remaining = n, first_alive = 0;
  while (remaining > 1) {
    if (chain.empty()) {
      while (!alive[first_alive]) ++first_alive;
      chain.push_back(first_alive);
    }
    const int a = chain.back();
    const int prev = chain.size() >= 2 ? chain[chain.size() - 2] : -1;
    // nearest alive cluster to a; the previous chain element wins ties (reciprocity)
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    if (prev >= 0) {
      best = prev;
      best_d = ward(a, prev);
    }
    for (int c = first_alive; c < n; ++c) {
      if (!alive[c] || c == a || c == prev) continue;
      const double dist = ward(a, c);
      if (dist < best_d) {
        best_d = dist;
        best = c;
      }
    }
    if (best == prev) {
      // reciprocal nearest neighbours: merge into slot min(a, prev)
      chain.pop_back();
      chain.pop_back();
      const int keep = std::min(a, prev), gone = std::max(a, prev);
      const double na = size[keep], nb = size[gone];
      for (int k = 0; k < d; ++k) {
        double& c = centroid[static_cast<size_t>(keep) * d + k];
        c = (na * c + nb * centroid[static_cast<size_t>(gone) * d + k]) / (na + nb);
      }
      merges.push_back({std::min(id[a], id[prev]), std::max(id[a], id[prev]), best_d,
                        size[a] + size[prev]});
      size[keep] += size[gone];
      alive[gone] = 0;
      id[keep] = next_id++;
      --remaining;
    } else {
      chain.push_back(best);
    }
  }
  // scipy orders the merges by height; the ids of later merges must follow that order
  std::vector<int> order(merges.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return merges[x].height < merges[y].height; });
  std::vector<int> renumber(merges.size());
  for (size_t r = 0; r < order.size(); ++r) renumber[order[r]] = n + static_cast<int>(r);
  std::vector<WardMerge> sorted;
  sorted.reserve(merges.size());
  for (int m : order) {
    WardMerge w = merges[m];
    if (w.a >= n) w.a = renumber[w.a - n];
    if (w.b >= n) w.b = renumber[w.b - n];
    if (w.a > w.b) std::swap(w.a, w.b);
    sorted.push_back(w);
  }
  return sorted;
}

std::vector<int> CutTree(const std::vector<WardMerge>& merges, int n, int k) {
  k = std::max(1, std::min(k, n));
  std::vector<int> parent(2 * n - 1);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (int m = 0; m < n - k; ++m) {
    parent[find(merges[m].a)] = n + m;
    parent[find(merges[m].b)] = n + m;
  }
  std::vector<int> labels(n, -1), label_of_root(2 * n - 1, -1);
  int next = 0;
  for (int i = 0; i < n; ++i) {
    const int root = find(i);
    if (label_of_root[root] < 0) label_of_root[root] = next++;
    labels[i] = label_of_root[root];
  }
  return labels;
}

}  // namespace clrvis
