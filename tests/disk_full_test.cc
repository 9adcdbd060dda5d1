// A full disk stops a run loudly and loses nothing: `clrvis run` on a short Reacher run whose
// comparisons.log lies on a tmpfs with room for one round's feedback (the run folder's
// comparisons.log is a symlink into it). Round 1's states do not fit: the write fails with
// ENOSPC, the learner stops with the reason, the launcher says it (exit 1), and no later round
// is trained on feedback that is not on disk. With room again, `clrvis run --resume` finishes
// the run with every round's feedback exactly once. Mounting needs root (CI runs as root); the
// test is skipped, saying so, without it.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "learner/comparison_dataset.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;

class DiskFullTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = ::testing::TempDir() + "/disk_full_" + std::to_string(getpid());
    run_dir_ = base_ + "/run";
    disk_ = base_ + "/disk";
    std::system(("rm -rf " + base_ + " && mkdir -p " + run_dir_ + " " + disk_).c_str());
    // in a mount namespace of this process (and the run's, its children): the tmpfs goes
    // with them even if the test dies. 40 KiB: one round of 300 Reacher states and its
    // ranking (about 32 KB), not two.
    if (unshare(CLONE_NEWNS) != 0 ||
        mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        mount("tmpfs", disk_.c_str(), "tmpfs", 0, "size=40k,mode=0755") != 0) {
      GTEST_SKIP() << "cannot mount a tmpfs (" << std::strerror(errno) << "): needs root";
    }
    mounted_ = true;
    ASSERT_EQ(
        symlink((disk_ + "/comparisons.log").c_str(), (run_dir_ + "/comparisons.log").c_str()), 0);
    testing::ShortRun run;
    run.rounds = 3;
    run.domain = testing::UniqueDomainId() + 34;
    std::ofstream(base_ + "/run.yaml") << testing::ShortRunConfig(run);
  }
  void TearDown() override {
    if (mounted_) umount2(disk_.c_str(), MNT_DETACH);
  }
  ChildProcess Launch(const std::string& args) {
    return testing::StartRun(args, base_ + "/launcher.log");
  }
  std::string launcher_log() { return ReadFile(base_ + "/launcher.log"); }

  std::string base_, run_dir_, disk_;
  bool mounted_ = false;
};

TEST_F(DiskFullTest, TheLearnerStopsWithTheReasonAndAResumeLosesNothing) {
  auto run = Launch(base_ + "/run.yaml --out " + run_dir_);
  ASSERT_EQ(run.Wait(240s), std::optional<int>(1)) << launcher_log();
  const std::string said = launcher_log();
  // the launcher's own words (the learner's log is beside it; its disk may be full too)
  EXPECT_NE(said.find("the learner stopped (exit code 1): "), std::string::npos) << said;
  EXPECT_NE(said.find("No space left on device"), std::string::npos) << said;
  EXPECT_NE(said.find("comparisons.log"), std::string::npos) << said;
  // round 0 was acknowledged and trained; nothing after the failed write was
  const auto before = testing::ReadLines(run_dir_ + "/metrics.csv");
  ASSERT_EQ(before.size(), 2u) << ReadFile(run_dir_ + "/metrics.csv");
  EXPECT_EQ(before[1].rfind("0,45.000,10240,", 0), 0u) << before[1];

  ASSERT_EQ(mount("tmpfs", disk_.c_str(), "tmpfs", MS_REMOUNT, "size=1m,mode=0755"), 0)
      << std::strerror(errno);
  auto resumed = Launch("--resume " + run_dir_);
  ASSERT_EQ(resumed.Wait(240s), std::optional<int>(0)) << launcher_log();
  const auto metrics = testing::ReadLines(run_dir_ + "/metrics.csv");
  ASSERT_EQ(metrics.size(), 4u) << ReadFile(run_dir_ + "/metrics.csv");
  EXPECT_EQ(metrics[1], before[1]);
  EXPECT_EQ(metrics[3].rfind("2,135.000,30720,", 0), 0u) << metrics[3];
  auto dataset = ComparisonDataset::Open(run_dir_ + "/comparisons.log", 11);
  ASSERT_TRUE(dataset.ok()) << dataset.status().ToString();
  ASSERT_EQ((*dataset)->rankings().size(), 3u);
  for (uint32_t round = 0; round < 3; ++round) {
    EXPECT_EQ((*dataset)->rankings()[round].round, round);
  }
  EXPECT_EQ((*dataset)->num_states(), 900u);
  EXPECT_EQ((*dataset)->recovered_tail_bytes(), 0u);  // the resume cut the torn record already
}

}  // namespace
}  // namespace clrvis
