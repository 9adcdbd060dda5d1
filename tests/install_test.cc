// clrvis installed and packaged, used where the source tree is not: `cmake --install` into a
// staging prefix puts the binary, configs, profile and gnuplot scripts in the usual places;
// `cpack -G DEB` makes a .deb whose Depends are Debian runtime packages; and the packaged
// binary, with the source tree (and so this build tree) hidden under an empty tmpfs in a mount
// namespace of its own, runs `clrvis experiment` on a tiny config, figures included.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;

off_t Size(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 ? st.st_size : -1;
}

// Runs `command` with /bin/sh, its output into `log`; its exit code.
int Shell(const std::string& command, const std::string& log, std::chrono::seconds limit = 600s) {
  auto p = testing::StartProcess({"/bin/sh", "-c", "(" + command + ") > " + log + " 2>&1"});
  EXPECT_TRUE(p.has_value());
  return p ? p->Wait(limit).value_or(-1) : -1;
}

class InstallTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::system(("rm -rf " + dir_ + " && mkdir -p " + dir_).c_str());
    ASSERT_NE(dir_.rfind(CLRVIS_SOURCE_DIR, 0), 0u) << "the test's folder is in the source tree";
  }
  void TearDown() override { std::system(("rm -rf " + dir_).c_str()); }
  std::string dir_ = ::testing::TempDir() + "/install_" + std::to_string(getpid());
};

TEST_F(InstallTest, TheInstalledAndPackagedBinaryNeedsNoSourceTree) {
  const std::string stage = dir_ + "/stage";
  ASSERT_EQ(Shell("cmake --install " + std::string(CLRVIS_BINARY_DIR) + " --prefix " + stage,
                  dir_ + "/install.log"),
            0)
      << ReadFile(dir_ + "/install.log");
  for (const char* f :
       {"bin/clrvis", "share/clrvis/configs/reacher.yaml", "share/clrvis/configs/swimmer.yaml",
        "share/clrvis/configs/half_cheetah.yaml", "share/clrvis/profiles/clrvis.xml",
        "share/clrvis/plots/plot_experiment.gp", "share/doc/clrvis/README.md",
        "share/doc/clrvis/docs/design.md"}) {
    EXPECT_GT(Size(stage + "/" + f), 0) << f;
  }

  // the package: Debian runtime packages only
  ASSERT_EQ(Shell("cd " + std::string(CLRVIS_BINARY_DIR) + " && cpack -G DEB -B " + dir_ + "/deb",
                  dir_ + "/cpack.log"),
            0)
      << ReadFile(dir_ + "/cpack.log");
  ASSERT_EQ(Shell("ls " + dir_ + "/deb/clrvis_*.deb", dir_ + "/deb.txt"), 0);
  std::string deb = ReadFile(dir_ + "/deb.txt");
  deb = deb.substr(0, deb.find('\n'));
  ASSERT_EQ(Shell("dpkg-deb -f " + deb + " Depends", dir_ + "/depends.txt"), 0);
  const std::string depends = ReadFile(dir_ + "/depends.txt");
  for (const char* package : {"libfastrtps2.9", "libmujoco", "libosmesa6", "libopencv-core",
                              "libyaml-cpp", "libzstd1", "libstdc++6"}) {
    EXPECT_NE(depends.find(package), std::string::npos) << package << " in " << depends;
  }
  EXPECT_EQ(depends.find("-dev"), std::string::npos) << depends;
  const std::string root = dir_ + "/root";
  ASSERT_EQ(Shell("dpkg-deb -x " + deb + " " + root, dir_ + "/extract.log"), 0);
  const std::string clrvis = root + "/usr/bin/clrvis";
  ASSERT_GT(Size(clrvis), 0);

  if (geteuid() != 0) GTEST_SKIP() << "hiding the source tree needs a mount namespace (root)";
  // a tiny experiment: one seed of CLRVis, DRLHP and oracle PPO, 2 rounds of 5120 steps
  std::ofstream(dir_ + "/reacher.yaml")
      << testing::ShippedConfigSections("reacher", {"env", "ppo"})
      << "learner: {feedback_interval: 5120, rounds: 2, states_per_round: 300}\n"
      << "actors: {count: 1}\n"
      << "reward_model: {initial_steps: 200, steps_per_round: 100}\n"
      << "embedder: {min_frames: 100, encoder: {steps: 10}}\n"
      << "labeler: {kind: simulated}\n"
      << "dds: {domain_id: " << testing::UniqueDomainId() << "}\n";
  const std::string out = dir_ + "/experiment";
  const std::string hidden = "mount -t tmpfs tmpfs " + std::string(CLRVIS_SOURCE_DIR) + " && ";
  ASSERT_EQ(Shell("unshare --mount --propagation private sh -c \"" + hidden + "test ! -e " +
                      CLRVIS_SOURCE_DIR + "/deploy && " + clrvis +
                      " config show swimmer | head -3 && " + clrvis + " experiment " + dir_ +
                      "/reacher.yaml --seeds 1 --jobs 1 --out " + out + "\"",
                  dir_ + "/experiment.log"),
            0)
      << ReadFile(dir_ + "/experiment.log");
  const std::string log = ReadFile(dir_ + "/experiment.log");
  EXPECT_NE(log.find("# CLRVis on swimmer"), std::string::npos) << log;  // the shipped config
  for (const char* job : {"clrvis-s0", "drlhp-s0", "oracle-s0"}) {
    EXPECT_GE(Size(out + "/jobs/" + job + "/DONE"), 0) << job;
  }
  for (const char* png : {"return_vs_human_seconds.png", "return_vs_env_steps.png",
                          "tsne_progression.png", "end_behaviour.png"}) {
    EXPECT_GT(Size(out + "/" + png), 10000) << png << "\n" << log;
  }
  EXPECT_GT(Size(out + "/plot_experiment.gp"), 0);  // beside its figures
}

}  // namespace
}  // namespace clrvis
