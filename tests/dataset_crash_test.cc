// kill -9 of a process appending to the comparison dataset, at arbitrary moments, repeatedly
// on the same file: reloading gives every acknowledged ranking, intact, and nothing corrupt.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <thread>

#include "learner/comparison_dataset.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

int CountAcks(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  int n = 0, last = -1;
  while (in >> word >> last) ++n;
  return n;
}

TEST(DatasetCrashTest, KillNineNeverLosesAnAcknowledgedRanking) {
  const std::string dir = ::testing::TempDir();
  const std::string data = dir + "/crash_" + std::to_string(getpid()) + ".log";
  unlink(data.c_str());
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> delay_ms(0, 150);
  int acked_total = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const std::string acks =
        dir + "/acks_" + std::to_string(getpid()) + "_" + std::to_string(trial);
    auto writer = testing::StartProcess(
        {"/bin/sh", "-c",
         "exec " + testing::BuiltProgram("tests/dataset_writer") + " " + data + " > " + acks});
    ASSERT_TRUE(writer.has_value());
    // kill mid-stream: once this trial's writer is appending (its first ack is out), at a
    // random moment after that
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (CountAcks(acks) < 1 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(5ms);
    }
    ASSERT_GE(CountAcks(acks), 1) << "the writer never got going";
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    writer->Signal(SIGKILL);
    ASSERT_EQ(writer->Wait(10s), std::optional<int>(128 + SIGKILL));
    acked_total += CountAcks(acks);

    auto d = ComparisonDataset::Open(data, 3);
    ASSERT_TRUE(d.ok()) << d.status().ToString();
    const auto& rankings = (*d)->rankings();
    // every acknowledged record is there; at most one more (written, killed before the ack)
    ASSERT_GE(static_cast<int>(rankings.size()), acked_total) << "trial " << trial;
    ASSERT_LE(static_cast<int>(rankings.size()), acked_total + 1) << "trial " << trial;
    acked_total = static_cast<int>(rankings.size());
    for (size_t n = 0; n < rankings.size(); ++n) {
      const ClusterRanking& r = rankings[n];
      ASSERT_EQ(r.round, n);
      ASSERT_TRUE(r.Validate().ok());
      ASSERT_EQ(r.clusters.size(), 4u);
      for (uint64_t c = 0; c < 4; ++c) {
        ASSERT_EQ(r.clusters[c].size(), 1 + (n + c) % 5);
        ASSERT_EQ(r.clusters[c][0], (c * 16 + n) % 64);
      }
    }
    EXPECT_EQ((*d)->num_states(), 64u);
  }
  EXPECT_GT(acked_total, 6);  // the writer got somewhere each time
  std::printf("%d rankings survived 6 kills\n", acked_total);
}

}  // namespace
}  // namespace clrvis
