// Ward clustering of a 2-D map (n points from a CSV, or 2000 generated ones) into 30
// clusters: median wall time over --runs, the labeler's cost per ranking.
//   ward_bench [POINTS.csv] [--runs R] [--labels OUT.txt]   (--labels: the cut, one per line)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include "embedder/npy.h"
#include "labeler/ward.h"

int main(int argc, char** argv) {
  int runs = 11;
  std::string path, labels_path;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--labels") && i + 1 < argc) {
      labels_path = argv[++i];
    } else {
      path = argv[i];
    }
  }
  Eigen::MatrixXd points;
  if (!path.empty()) {
    auto m = clrvis::ReadMatrix(path);
    if (!m.ok()) {
      std::fprintf(stderr, "%s\n", m.status().ToString().c_str());
      return 1;
    }
    points = *m;
  } else {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> g(0.0, 1.0);
    points.resize(2000, 2);
    for (int i = 0; i < 2000; ++i) points.row(i) << 20 * g(rng) + (i % 7) * 15, 20 * g(rng);
  }
  std::vector<double> times;
  std::vector<int> labels;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    auto merges = clrvis::WardLinkage(points);
    labels = clrvis::CutTree(*merges, static_cast<int>(points.rows()), 30);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (labels.empty()) return 1;
  }
  if (!labels_path.empty()) {
    FILE* f = std::fopen(labels_path.c_str(), "w");
    if (f == nullptr) return 1;
    for (int l : labels) std::fprintf(f, "%d\n", l);
    std::fclose(f);
  }
  std::sort(times.begin(), times.end());
  std::printf("ward: %lld points, median of %d runs %.4f s (min %.4f)\n",
              static_cast<long long>(points.rows()), runs, times[times.size() / 2], times[0]);
  return 0;
}
