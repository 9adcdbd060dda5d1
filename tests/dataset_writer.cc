// dataset_writer PATH: appends rankings to the comparison dataset at PATH forever, printing
// "ack N" after each one is acknowledged (durable). The crash test kills it with SIGKILL at
// an arbitrary moment. Ranking N is a pure function of N, so the test can check contents.
// Resumes numbering from what the dataset already holds.
#include <cstdio>

#include "learner/comparison_dataset.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: dataset_writer PATH\n");
    return 2;
  }
  auto opened = clrvis::ComparisonDataset::Open(argv[1], 3);
  if (!opened.ok()) {
    std::fprintf(stderr, "dataset_writer: %s\n", opened.status().ToString().c_str());
    return 1;
  }
  auto& d = *opened;
  std::vector<uint64_t> ids;
  Eigen::MatrixXd states(3, 64);
  for (int i = 0; i < 64; ++i) {
    ids.push_back(static_cast<uint64_t>(i));
    states.col(i) << i, 2 * i, 3 * i;
  }
  if (!d->AddStates(ids, states).ok()) return 1;
  for (uint32_t n = static_cast<uint32_t>(d->rankings().size());; ++n) {
    clrvis::ClusterRanking r;
    r.round = n;
    r.labeler_id = "writer";
    r.human_seconds = n;
    for (uint64_t c = 0; c < 4; ++c) {
      std::vector<uint64_t> cluster;
      for (uint64_t k = 0; k < 1 + (n + c) % 5; ++k) cluster.push_back((c * 16 + k + n) % 64);
      r.clusters.push_back(cluster);
    }
    const clrvis::Status s = d->AddRanking(r);
    if (!s.ok()) {
      std::fprintf(stderr, "dataset_writer: %s\n", s.ToString().c_str());
      return 1;
    }
    std::printf("ack %u\n", n);
    std::fflush(stdout);
  }
}
