#include "core/shm_cleanup.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <utime.h>

#include <algorithm>
#include <fstream>

namespace clrvis {
namespace {

class ShmCleanupTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(mkdir(dir_.c_str(), 0755), 0); }
  void TearDown() override {
    for (const char* f :
         {"fastrtps_00000000000000aa", "fastrtps_00000000000000aa_el", "fastrtps_00000000000000bb",
          "fastrtps_00000000000000bb_el", "fastrtps_00000000000000cc",
          "fastrtps_00000000000000cc_el", "fastrtps_port7411", "fastrtps_port7411_el",
          "sem.fastrtps_port7411_mutex", "unrelated_el"}) {
      unlink((dir_ + "/" + f).c_str());
    }
    rmdir(dir_.c_str());
  }
  // a file `name` last changed `age_s` ago
  void Make(const std::string& name, int age_s) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << "x";
    struct utimbuf t = {time(nullptr) - age_s, time(nullptr) - age_s};
    ASSERT_EQ(utime(path.c_str(), &t), 0);
  }
  bool Has(const std::string& name) { return access((dir_ + "/" + name).c_str(), F_OK) == 0; }

  std::string dir_ = ::testing::TempDir() + "/shm_" + std::to_string(getpid());
};

// the files of a dead owner go, a living owner's and a new one's stay, nothing else is touched
TEST_F(ShmCleanupTest, RemovesWhatNoProcessHolds) {
  for (const char* f : {"fastrtps_00000000000000aa", "fastrtps_00000000000000aa_el",  // dead
                        "fastrtps_00000000000000bb", "fastrtps_00000000000000bb_el",  // alive
                        "fastrtps_port7411", "fastrtps_port7411_el",                  // dead
                        "sem.fastrtps_port7411_mutex", "unrelated_el"}) {
    Make(f, 60);
  }
  Make("fastrtps_00000000000000cc", 0);  // just made: its owner may not have locked it yet
  Make("fastrtps_00000000000000cc_el", 0);
  const int held = open((dir_ + "/fastrtps_00000000000000bb_el").c_str(), O_RDONLY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(flock(held, LOCK_EX | LOCK_NB), 0);  // a living participant's lock

  ShmCleanup c = CleanStaleShm(5.0, dir_);
  std::sort(c.removed.begin(), c.removed.end());
  EXPECT_EQ(c.removed,
            (std::vector<std::string>{"fastrtps_00000000000000aa", "fastrtps_00000000000000aa_el",
                                      "fastrtps_port7411", "fastrtps_port7411_el",
                                      "sem.fastrtps_port7411_mutex"}));
  EXPECT_EQ(c.in_use, 2);
  EXPECT_TRUE(Has("fastrtps_00000000000000bb") && Has("fastrtps_00000000000000bb_el"));
  EXPECT_TRUE(Has("fastrtps_00000000000000cc") && Has("unrelated_el"));
  close(held);
  // the owner gone, its files go too
  EXPECT_EQ(CleanStaleShm(5.0, dir_).removed.size(), 2u);
  EXPECT_FALSE(Has("fastrtps_00000000000000bb"));
}

// while a run lives, a dead participant's port files stay (its peers still send to them) and
// its segments go; the ports go with the next full clean-up
TEST_F(ShmCleanupTest, SegmentsAloneLeavesADeadParticipantsPorts) {
  for (const char* f :
       {"fastrtps_00000000000000aa", "fastrtps_00000000000000aa_el", "fastrtps_port7411",
        "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex"}) {
    Make(f, 60);
  }
  ShmCleanup c = CleanStaleShm(5.0, dir_, ShmZombies::kSegments);
  std::sort(c.removed.begin(), c.removed.end());
  EXPECT_EQ(c.removed, (std::vector<std::string>{"fastrtps_00000000000000aa",
                                                 "fastrtps_00000000000000aa_el"}));
  EXPECT_TRUE(Has("fastrtps_port7411") && Has("fastrtps_port7411_el") &&
              Has("sem.fastrtps_port7411_mutex"));
  EXPECT_EQ(CleanStaleShm(5.0, dir_).removed.size(), 3u);
  EXPECT_FALSE(Has("fastrtps_port7411"));
}

}  // namespace
}  // namespace clrvis
