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
  // active clusters: centroid (one array per coordinate), size, id in scipy numbering. A dead
  // cluster gets an infinite centroid, so it is never anyone's nearest neighbour.
  std::vector<std::vector<double>> centroid(d, std::vector<double>(n));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) centroid[k][i] = points(i, k);
  std::vector<double> size(n, 1.0);
  std::vector<int> id(n);
  std::iota(id.begin(), id.end(), 0);
  std::vector<double> dist(n);
  // squared Ward distance of cluster a to every cluster, into dist (vectorisable)
  auto distances_from = [&](int a) {
    std::fill(dist.begin(), dist.end(), 0.0);
    for (int k = 0; k < d; ++k) {
      const double* c = centroid[k].data();
      const double ca = c[a];
      for (int j = 0; j < n; ++j) dist[j] += (c[j] - ca) * (c[j] - ca);
    }
    const double na = size[a];
    for (int j = 0; j < n; ++j) dist[j] *= 2.0 * na * size[j] / (na + size[j]);
  };
  std::vector<WardMerge> merges;
  merges.reserve(n - 1);
  std::vector<int> chain;
  std::vector<char> alive(n, 1);
  int next_id = n, remaining = n, first_alive = 0;
  while (remaining > 1) {
    if (chain.empty()) {
      while (!alive[first_alive]) ++first_alive;
      chain.push_back(first_alive);
    }
    const int a = chain.back();
    const int prev = chain.size() >= 2 ? chain[chain.size() - 2] : -1;
    distances_from(a);
    // nearest alive cluster to a; the previous chain element wins ties (reciprocity), then
    // the lowest index
    int best = prev;
    double best_d = prev >= 0 ? dist[prev] : std::numeric_limits<double>::infinity();
    for (int c = first_alive; c < n; ++c) {
      if (c != a && dist[c] < best_d) {
        best_d = dist[c];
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
        double* c = centroid[k].data();
        c[keep] = (na * c[keep] + nb * c[gone]) / (na + nb);
        c[gone] = std::numeric_limits<double>::infinity();
      }
      merges.push_back({std::min(id[a], id[prev]), std::max(id[a], id[prev]), std::sqrt(best_d),
                        static_cast<int>(na + nb)});
      size[keep] = na + nb;
      size[gone] = 1.0;  // keeps inf * size finite-free: inf * positive = inf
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
