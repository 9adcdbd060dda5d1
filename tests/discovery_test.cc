// Discovery that recovers (core/dds/peer_watch.h), with real node processes alone on their
// partition: a node that never meets the roles it works with makes itself again with a new
// participant after dds.discovery_deadline_s and a back-off, saying how often in its status
// (discovery_restarts) — an actor for as long as it runs (on another host nobody else would
// start it again), the embedder three participants in all, then exit 75 for the supervisor to
// start it again (deploy/run/supervisor.h). Neither waits for ever while saying it is fine: past
// 10 s without its peers a node is DEGRADED, naming them.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>

#include "tests/support/processes.h"
#include "tests/support/status_watch.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::CounterOf;
using testing::ReadFile;

class DiscoveryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = ::testing::TempDir() + "/discovery_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + base_ + " && mkdir -p " + base_).c_str());
    config_ = base_ + "/config.yaml";
  }
  void TearDown() override {
    if (!HasFailure()) std::system(("rm -rf " + base_).c_str());
  }
  void WriteConfig(double deadline_s) {
    std::ofstream(config_) << "env: {name: reacher}\n"
                           << "dds: {domain_id: " << domain_
                           << ", discovery_deadline_s: " << deadline_s << "}\n";
  }
  // `clrvis NODE --config ... --status-file base_/NODE.status.json` on the test's partition
  ChildProcess Start(const std::string& node) {
    auto p = testing::StartClrvis(node + " --config " + config_ + " --partition " +
                                      testing::UniquePartition() + " --status-file " + base_ + "/" +
                                      node + ".status.json",
                                  Log(node));
    EXPECT_TRUE(p.has_value());
    return std::move(*p);
  }
  std::string Log(const std::string& node) const { return base_ + "/" + node + ".log"; }

  std::string base_, config_;
  int domain_ = testing::UniqueDomainId() + 40;
  testing::StatusWatch watch_{domain_, testing::UniquePartition()};
};

TEST_F(DiscoveryTest, ALoneActorMakesItselfAgainForAsLongAsItRuns) {
  // each participant lives 3 s, long enough for its statuses to reach the test's reader
  WriteConfig(3);
  ChildProcess actor = Start("actor");
  // 3 s deadline, then 2 s and 4 s of back-off: its third participant, seconds later
  ASSERT_TRUE(watch_.WaitForCounter("actor-0", "discovery_restarts", 2, 60s))
      << ReadFile(Log("actor"));
  actor.Signal(SIGINT);
  EXPECT_EQ(actor.Wait(30s), std::optional<int>(0)) << ReadFile(Log("actor"));
}

TEST_F(DiscoveryTest, ALoneEmbedderGivesUpAfterThreeParticipantsForItsSupervisor) {
  WriteConfig(1);
  ChildProcess embedder = Start("embedder");
  EXPECT_EQ(embedder.Wait(60s), std::optional<int>(75)) << ReadFile(Log("embedder"));
  const NodeReport last = testing::StatusFile(base_ + "/embedder.status.json");
  EXPECT_EQ(CounterOf(last, "discovery_restarts"), 2);
  EXPECT_EQ(last.health, Health::kDegraded);
  EXPECT_NE(last.detail.find("learner, labeler, actor"), std::string::npos) << last.detail;
}

TEST_F(DiscoveryTest, ANodeWaitingForItsPeersPastTenSecondsSaysSo) {
  WriteConfig(0);  // it waits for ever: and says what for
  ChildProcess labeler = Start("labeler");
  ASSERT_TRUE(watch_.WaitFor(
      "simulated-0",
      [](const NodeReport& r) {
        return r.health == Health::kDegraded &&
               r.detail.find("for its learner, embedder, actor to match") != std::string::npos;
      },
      60s))
      << ReadFile(Log("labeler"));
  EXPECT_EQ(CounterOf(watch_.last("simulated-0"), "discovery_restarts"), 0);
  labeler.Signal(SIGINT);
  EXPECT_EQ(labeler.Wait(30s), std::optional<int>(0)) << ReadFile(Log("labeler"));
}

}  // namespace
}  // namespace clrvis
