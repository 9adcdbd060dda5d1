// Actors on another host, for real: two network namespaces joined by a veth pair stand for two
// machines. `clrvis run` (learner, embedder, labeler, no actors of its own) runs in the first;
// two `clrvis actor`s run in the second, each with a private /dev/shm, so shared memory cannot
// carry anything between the "hosts" and every byte goes over UDP. They find the learner
// through a Fast DDS discovery server (started by `clrvis run --serve-discovery`) or through
// unicast peers; the run finishes with the remote actors' rollouts and frames, and the remote
// actors stop by themselves when the learner is done. Needs root (CI runs as root).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "tests/support/subprocess.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;

int Sh(const std::string& command) { return std::system(command.c_str()); }

class NetnsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
    tag_ = std::to_string(getpid() % 100000);
    a_ = "clrvis-a" + tag_;
    b_ = "clrvis-b" + tag_;
    subnet_ = "10.23" + std::to_string(getpid() % 10) + "." + std::to_string(getpid() % 250);
    const std::string va = "cva" + tag_, vb = "cvb" + tag_;
    ASSERT_EQ(Sh("ip netns add " + a_ + " && ip netns add " + b_ + " && ip link add " + va +
                 " type veth peer name " + vb + " && ip link set " + va + " netns " + a_ +
                 " && ip link set " + vb + " netns " + b_ + " && ip -n " + a_ + " addr add " +
                 subnet_ + ".1/24 dev " + va + " && ip -n " + b_ + " addr add " + subnet_ +
                 ".2/24 dev " + vb + " && ip -n " + a_ + " link set " + va + " up && ip -n " +
                 b_ + " link set " + vb + " up && ip -n " + a_ + " link set lo up && ip -n " +
                 b_ + " link set lo up"),
              0);
    created_ = true;
    dir_ = ::testing::TempDir() + "/netns_" + tag_ + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    Sh("rm -rf " + dir_ + " && mkdir -p " + dir_);
    config_ = dir_ + "/config.yaml";
    std::ofstream(config_) << testing::ShippedConfigSections("reacher", {"env", "ppo"})
                           << "learner: {feedback_interval: 10240, rounds: 2, states_per_round: "
                              "300}\nreward_model: {initial_steps: 200, steps_per_iteration: "
                              "100}\nembedder: {min_frames: 100, encoder: {steps: 10}}\n";
  }
  void TearDown() override {
    actors_.clear();  // kills any still running
    run_.reset();
    if (created_) Sh("ip netns del " + a_ + "; ip netns del " + b_);
  }
  // `clrvis run` in namespace A with `discovery` options for its nodes
  void StartRun(const std::string& discovery) {
    auto p = testing::Subprocess::Start(
        {"/bin/sh", "-c",
         "exec ip netns exec " + a_ + " " + testing::BuiltProgram("deploy/clrvis") + " run " +
             config_ + " --out " + dir_ + "/run --actors 0 --domain 7 --partition p" + tag_ +
             " --status-every 2 " + discovery + " > " + dir_ + "/launcher.log 2>&1"});
    ASSERT_TRUE(p.has_value());
    run_.emplace(std::move(*p));
  }
  // a `clrvis actor` in namespace B with its own /dev/shm
  void StartActor(int k, const std::string& discovery) {
    auto p = testing::Subprocess::Start(
        {"/usr/bin/unshare", "-m", "/bin/sh", "-c",
         "mount -t tmpfs tmpfs /dev/shm && exec ip netns exec " + b_ + " " +
             testing::BuiltProgram("deploy/clrvis") + " actor --config " + config_ +
             " --domain 7 --partition p" + tag_ + " --id remote-" + std::to_string(k) +
             " --index " + std::to_string(k) + " " + discovery + " > " + dir_ + "/remote-" +
             std::to_string(k) + ".log 2>&1"});
    ASSERT_TRUE(p.has_value());
    actors_.push_back(std::move(*p));
  }
  void ExpectTheRunFinishedOnRemoteActors() {
    ASSERT_EQ(run_->Wait(180s), std::optional<int>(0)) << ReadFile(dir_ + "/launcher.log");
    const std::string metrics = ReadFile(dir_ + "/run/metrics.csv");
    EXPECT_NE(metrics.find("\n1,90.000,20480,"), std::string::npos) << metrics;
    const std::string learner = ReadFile(dir_ + "/run/logs/learner.log");
    EXPECT_NE(learner.find("learner: finished at round 1"), std::string::npos) << learner;
    EXPECT_NE(learner.find("frames 600 (0 stale, 0 malformed)"), std::string::npos) << learner;
    uint64_t steps = 0;
    for (size_t k = 0; k < actors_.size(); ++k) {
      EXPECT_EQ(actors_[k].Wait(30s), std::optional<int>(0));  // stopped by themselves
      const std::string log = ReadFile(dir_ + "/remote-" + std::to_string(k) + ".log");
      EXPECT_NE(log.find("the learner finished the run"), std::string::npos) << log;
      const size_t at = log.find("stopping after ");
      ASSERT_NE(at, std::string::npos) << log;
      steps += std::strtoull(log.c_str() + at + 15, nullptr, 10);
    }
    EXPECT_GE(steps, 20480u);  // every rollout came from the other host
  }

  std::string tag_, a_, b_, subnet_, dir_, config_;
  bool created_ = false;
  std::optional<testing::Subprocess> run_;
  std::vector<testing::Subprocess> actors_;
};

TEST_F(NetnsTest, RemoteActorsJoinThroughADiscoveryServer) {
  const std::string server = "--discovery-server " + subnet_ + ".1:11811";
  StartRun(server + " --serve-discovery");
  std::this_thread::sleep_for(1s);
  StartActor(0, server);
  StartActor(1, server);
  ExpectTheRunFinishedOnRemoteActors();
}

TEST_F(NetnsTest, RemoteActorsJoinThroughUnicastPeers) {
  StartRun("--peers " + subnet_ + ".2");
  StartActor(0, "--peers " + subnet_ + ".1");
  StartActor(1, "--peers " + subnet_ + ".1");
  ExpectTheRunFinishedOnRemoteActors();
}

}  // namespace
}  // namespace clrvis
