// Actors on another host, for real: two network namespaces joined by a veth pair stand for two
// machines. `clrvis run` (learner, embedder, labeler, no actors of its own) runs in the first;
// two `clrvis actor`s run in the second, each with a private /dev/shm, so shared memory cannot
// carry anything between the "hosts" and every byte goes over UDP. They find the learner
// through a Fast DDS discovery server (started by `clrvis run --serve-discovery`, without
// security: --insecure) or through unicast peers with DDS Security (the run's keystore made by
// `clrvis security init`, the actors' host given only an identity of its own by `clrvis
// security add` and `export`, and permissions for the run's partition only by `security
// grant`); the run finishes with the remote actors' rollouts and frames, the remote
// actors stop by themselves when the learner is done, and what the run computed is, byte for
// byte, what the same config computes with both actors on one host. And a run all on one host
// cannot be joined from the other. Needs root (CI runs as root).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "deploy/run/run_compare.h"
#include "tests/support/processes.h"
#include "tests/support/status_watch.h"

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
    ASSERT_EQ(
        Sh("ip netns add " + a_ + " && ip netns add " + b_ + " && ip link add " + va +
           " type veth peer name " + vb + " && ip link set " + va + " netns " + a_ +
           " && ip link set " + vb + " netns " + b_ + " && ip -n " + a_ + " addr add " + subnet_ +
           ".1/24 dev " + va + " && ip -n " + b_ + " addr add " + subnet_ + ".2/24 dev " + vb +
           " && ip -n " + a_ + " link set " + va + " up && ip -n " + b_ + " link set " + vb +
           " up && ip -n " + a_ + " link set lo up && ip -n " + b_ + " link set lo up"),
        0);
    created_ = true;
    dir_ = ::testing::TempDir() + "/netns_" + tag_ + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    Sh("rm -rf " + dir_ + " && mkdir -p " + dir_);
    config_ = dir_ + "/config.yaml";
    std::ofstream(config_) << testing::ShippedConfigSections("reacher", {"env", "ppo"})
                           << "learner: {feedback_interval: 10240, rounds: 2, states_per_round: "
                              "300}\nreward_model: {initial_steps: 200, steps_per_round: "
                              "100}\nembedder: {min_frames: 100, encoder: {steps: 10}}\n"
                              "actors: {count: 2}\n";
  }
  void TearDown() override {
    actors_.clear();  // kills any still running
    run_.reset();
    if (created_) Sh("ip netns del " + a_ + "; ip netns del " + b_);
  }
  // `clrvis run` in namespace A with `discovery` options for its nodes and `local_actors` of
  // its own
  void StartRun(const std::string& discovery, int local_actors = 0) {
    auto p = testing::StartProcess(
        {"/bin/sh", "-c",
         "exec ip netns exec " + a_ + " " + testing::BuiltProgram("deploy/clrvis") + " run " +
             config_ + " --out " + dir_ + "/run --actors " + std::to_string(local_actors) +
             " --domain 7 --partition p" + tag_ + " --status-every 2 " + discovery + " > " + dir_ +
             "/launcher.log 2>&1"});
    ASSERT_TRUE(p.has_value());
    run_.emplace(std::move(*p));
  }
  // a `clrvis actor` in namespace B with its own /dev/shm
  void StartActor(int k, const std::string& discovery) {
    auto p = testing::StartProcess(
        {"/usr/bin/unshare", "-m", "/bin/sh", "-c",
         "mount -t tmpfs tmpfs /dev/shm && exec ip netns exec " + b_ + " " +
             testing::BuiltProgram("deploy/clrvis") + " actor --config " + config_ +
             " --domain 7 --partition p" + tag_ + " --id remote-" + std::to_string(k) +
             " --status-file " + dir_ + "/remote-" + std::to_string(k) + ".status.json " +
             discovery + " > " + dir_ + "/remote-" + std::to_string(k) + ".log 2>&1"});
    ASSERT_TRUE(p.has_value());
    actors_.push_back(std::move(*p));
  }
  void ExpectTheRunFinishedOnRemoteActors() {
    // (minutes under the asan preset on a loaded machine: a slow run is not a failure)
    ASSERT_EQ(run_->Wait(600s), std::optional<int>(0)) << ReadFile(dir_ + "/launcher.log");
    const std::string metrics = ReadFile(dir_ + "/run/metrics.csv");
    EXPECT_NE(metrics.find("\n1,90.000,20480,"), std::string::npos) << metrics;
    const NodeReport learner = testing::StatusFile(dir_ + "/run/logs/learner.status.json");
    EXPECT_EQ(testing::CounterOf(learner, "finished"), 1);
    EXPECT_EQ(learner.round, 1u);
    // every state came (more if a stalled actor's slots were dealt again: the copies that come
    // late are stale, counted and dropped)
    EXPECT_GE(testing::CounterOf(learner, "frames"), 600);
    EXPECT_EQ(testing::CounterOf(learner, "malformed_frames"), 0);
    int64_t steps = 0;
    for (size_t k = 0; k < actors_.size(); ++k) {
      EXPECT_EQ(actors_[k].Wait(30s), std::optional<int>(0));  // stopped by themselves
      const NodeReport actor =
          testing::StatusFile(dir_ + "/remote-" + std::to_string(k) + ".status.json");
      EXPECT_EQ(testing::CounterOf(actor, "learner_finished"), 1)
          << ReadFile(dir_ + "/remote-" + std::to_string(k) + ".log");
      steps += testing::CounterOf(actor, "steps");
    }
    // every rollout came from the other host (the run has no actor of its own); an actor's
    // counters start again with a participant it made anew, so they may sum to less
    EXPECT_GT(steps, 0);
    // the same config with both actors on this host (no namespaces) computes the same bytes
    auto local =
        testing::StartProcess({"/bin/sh", "-c",
                               testing::BuiltProgram("deploy/clrvis") + " run " + config_ +
                                   " --out " + dir_ + "/local --actors 2 --domain 8 --partition q" +
                                   tag_ + " > " + dir_ + "/local.log 2>&1"});
    ASSERT_TRUE(local.has_value());
    ASSERT_EQ(local->Wait(600s), std::optional<int>(0)) << ReadFile(dir_ + "/local.log");
    const auto difference = cli::FirstDifference(dir_ + "/run", dir_ + "/local");
    EXPECT_FALSE(difference.has_value()) << difference->Describe();
  }

  std::string tag_, a_, b_, subnet_, dir_, config_;
  bool created_ = false;
  std::optional<ChildProcess> run_;
  std::vector<ChildProcess> actors_;
};

TEST_F(NetnsTest, RemoteActorsJoinThroughADiscoveryServer) {
  const std::string server = "--discovery-server " + subnet_ + ".1:11811 --insecure";
  StartRun(server + " --serve-discovery");
  const std::string joins = server + " --run-id " + testing::RunIdOf(dir_ + "/run");
  StartActor(0, joins);
  StartActor(1, joins);
  ExpectTheRunFinishedOnRemoteActors();
}

TEST_F(NetnsTest, RemoteActorsJoinASecureRunThroughUnicastPeers) {
  // as docs/running.md says: the actors' host has an identity of its own (actor-host2) with per-run
  // grants only, the run permissions for its partition only (--permissions-ca), and the
  // actors' host those of `security grant` for that partition
  const std::string clrvis = testing::BuiltProgram("deploy/clrvis");
  const std::string keys = dir_ + "/keys", log = " >> " + dir_ + "/keys.log";
  ASSERT_EQ(Sh(clrvis + " security init " + keys + log + " && " + clrvis + " security add " + keys +
               " actor-host2 --role actor --per-run-only" + log + " && " + clrvis +
               " security export " + keys + " --identity actor-host2 --out " + dir_ +
               "/actor-host-keys" + log + " && " + clrvis + " security grant " + keys +
               " actor-host2 --partition p" + tag_ + " --out " + dir_ + "/actor-host2.p7s" + log),
            0)
      << ReadFile(dir_ + "/keys.log");
  std::ofstream(config_, std::ios::app) << "security: {keystore: keys}\n";
  StartRun("--peers " + subnet_ + ".2 --permissions-ca " + keys + ".ca");
  // the actors start at the same moment as the run: a secure handshake that stalls is made
  // again (core/dds/peer_watch.h)
  const std::string joins = "--peers " + subnet_ + ".1 --keystore " + dir_ +
                            "/actor-host-keys --identity actor-host2 --permissions " + dir_ +
                            "/actor-host2.p7s";
  StartActor(0, joins);
  StartActor(1, joins);
  ExpectTheRunFinishedOnRemoteActors();
  EXPECT_NE(ReadFile(dir_ + "/launcher.log").find("permissions for this partition only"),
            std::string::npos)
      << ReadFile(dir_ + "/launcher.log");
}

// Without a keystore, a run across hosts is refused unless it says --insecure.
TEST_F(NetnsTest, ARunAcrossHostsWithoutAKeystoreIsRefused) {
  StartRun("--peers " + subnet_ + ".2");
  ASSERT_EQ(run_->Wait(60s), std::optional<int>(2));
  EXPECT_NE(ReadFile(dir_ + "/launcher.log").find("--insecure"), std::string::npos)
      << ReadFile(dir_ + "/launcher.log");
}

// A run all on one host (every actor local, no peers, no discovery server) has UDP on loopback
// only: an actor on the other host that knows the run's address and partition (unicast peers)
// never joins it, and the run finishes with its own actors alone.
TEST_F(NetnsTest, AOneHostRunCannotBeJoinedFromAnotherHost) {
  StartRun("", /*local_actors=*/2);
  StartActor(0, "--peers " + subnet_ + ".1 --insecure");
  ASSERT_EQ(run_->Wait(600s), std::optional<int>(0)) << ReadFile(dir_ + "/launcher.log");
  EXPECT_NE(ReadFile(dir_ + "/launcher.log").find("this host only"), std::string::npos);
  actors_[0].Signal(SIGINT);
  ASSERT_TRUE(actors_[0].Wait(30s).has_value());
  const NodeReport remote = testing::StatusFile(dir_ + "/remote-0.status.json");
  EXPECT_EQ(testing::CounterOf(remote, "steps"), 0) << ReadFile(dir_ + "/remote-0.log");
  EXPECT_EQ(testing::CounterOf(remote, "policy_version"), 0);
  EXPECT_EQ(testing::CounterOf(remote, "learner_finished"), 0);
  const NodeReport learner = testing::StatusFile(dir_ + "/run/logs/learner.status.json");
  EXPECT_EQ(testing::CounterOf(learner, "finished"), 1);
  EXPECT_EQ(testing::CounterOf(learner, "frames"), 600);
}

}  // namespace
}  // namespace clrvis
