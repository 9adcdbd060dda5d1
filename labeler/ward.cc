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
  // the clusters alive, packed in order of their slot (the lowest point index they hold, so
  // "lowest slot" breaks ties as before): centroid (one array per coordinate), size, scipy id.
  // A merge removes the higher slot by shifting the rest down, so every scan reads only
  // clusters that are alive.
  std::vector<std::vector<double>> centroid(d, std::vector<double>(n));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) centroid[k][i] = points(i, k);
  std::vector<double> size(n, 1.0);
  std::vector<int> id(n), slot(n), pos(n);  // pos: a slot's place in the packed arrays
  std::iota(id.begin(), id.end(), 0);
  std::iota(slot.begin(), slot.end(), 0);
  std::iota(pos.begin(), pos.end(), 0);
  std::vector<double> dist(n);
  int alive = n;
  // squared Ward distance of the cluster at place a to every place, into dist (vectorisable)
  auto distances_from = [&](int a) {
    std::fill(dist.begin(), dist.begin() + alive, 0.0);
    for (int k = 0; k < d; ++k) {
      const double* c = centroid[k].data();
      const double ca = c[a];
      for (int j = 0; j < alive; ++j) dist[j] += (c[j] - ca) * (c[j] - ca);
    }
    const double na = size[a];
    for (int j = 0; j < alive; ++j) dist[j] *= 2.0 * na * size[j] / (na + size[j]);
  };
  std::vector<WardMerge> merges;
  merges.reserve(n - 1);
  std::vector<int> chain;  // slots
  int next_id = n;
  while (alive > 1) {
    if (chain.empty()) chain.push_back(slot[0]);
    const int a = pos[chain.back()];
    const int prev = chain.size() >= 2 ? pos[chain[chain.size() - 2]] : -1;
    distances_from(a);
    // nearest alive cluster to a; the previous chain element wins ties (reciprocity), then
    // the lowest slot
    int best = prev;
    double best_d = prev >= 0 ? dist[prev] : std::numeric_limits<double>::infinity();
    for (int c = 0; c < alive; ++c) {
      if (c != a && dist[c] < best_d) {
        best_d = dist[c];
        best = c;
      }
    }
    if (best == prev) {
      // reciprocal nearest neighbours: merge into the lower slot's place, remove the other
      chain.pop_back();
      chain.pop_back();
      const int keep = std::min(a, prev), gone = std::max(a, prev);
      const double na = size[keep], nb = size[gone];
      for (int k = 0; k < d; ++k) {
        double* c = centroid[k].data();
        c[keep] = (na * c[keep] + nb * c[gone]) / (na + nb);
      }
      merges.push_back({std::min(id[a], id[prev]), std::max(id[a], id[prev]), std::sqrt(best_d),
                        static_cast<int>(na + nb)});
      size[keep] = na + nb;
      id[keep] = next_id++;
      auto remove = [&](auto* v) {
        std::copy(v->begin() + gone + 1, v->begin() + alive, v->begin() + gone);
      };
      for (int k = 0; k < d; ++k) remove(&centroid[k]);
      remove(&size);
      remove(&id);
      remove(&slot);
      --alive;
      for (int q = gone; q < alive; ++q) pos[slot[q]] = q;
    } else {
      chain.push_back(slot[best]);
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
