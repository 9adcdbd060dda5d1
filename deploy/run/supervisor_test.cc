// The launcher's supervision: what the run does when a node ends (the restart policy), and a
// Supervisor of real processes that restarts an actor that crashed and ends the run when the
// learner does.
#include "deploy/run/supervisor.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace clrvis::cli {
namespace {

TEST(SupervisorTest, TheRestartPolicy) {
  EXPECT_EQ(OnNodeExit(NodeRole::kLearner, 0), ExitAction::kRunFinished);
  EXPECT_EQ(OnNodeExit(NodeRole::kLearner, 1), ExitAction::kRunFailed);
  EXPECT_EQ(OnNodeExit(NodeRole::kLearner, 128 + 9), ExitAction::kRunFailed);
  EXPECT_EQ(OnNodeExit(NodeRole::kActor, 0), ExitAction::kNothing);  // heard the learner finish
  EXPECT_EQ(OnNodeExit(NodeRole::kActor, 128 + 9), ExitAction::kRestart);
  EXPECT_EQ(OnNodeExit(NodeRole::kActor, 1), ExitAction::kRestart);
  for (NodeRole role : {NodeRole::kEmbedder, NodeRole::kLabeler, NodeRole::kDiscoveryServer}) {
    EXPECT_EQ(OnNodeExit(role, 0), ExitAction::kRunFailed);
    EXPECT_EQ(OnNodeExit(role, 2), ExitAction::kRunFailed);
  }
  // a stalled discovery: the embedder and labeler have done nothing yet and start again
  EXPECT_EQ(OnNodeExit(NodeRole::kEmbedder, kExitDiscoveryStalled), ExitAction::kRestart);
  EXPECT_EQ(OnNodeExit(NodeRole::kLabeler, kExitDiscoveryStalled), ExitAction::kRestart);
  EXPECT_EQ(OnNodeExit(NodeRole::kLearner, kExitDiscoveryStalled), ExitAction::kRunFailed);
  EXPECT_EQ(OnNodeExit(NodeRole::kDiscoveryServer, kExitDiscoveryStalled), ExitAction::kRunFailed);
}

class SupervisorProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    run_.dir = ::testing::TempDir() + "/supervisor_" + std::to_string(getpid());
    std::system(("rm -rf " + run_.dir + " && mkdir -p " + run_.dir + "/logs").c_str());
  }
  NodeSpec Node(const std::string& name, NodeRole role, const std::string& script) {
    return {name, role, {"/bin/sh", "-c", script}};
  }
  RunFolder run_;
};

// an actor that crashes the first time is started again; the learner's exit 0 ends the run
TEST_F(SupervisorProcessTest, RestartsACrashedActorAndFinishesWithTheLearner) {
  const std::string flag = run_.dir + "/crashed_once";
  Supervisor s(run_, {Node("learner", NodeRole::kLearner, "sleep 3; exit 0"),
                      Node("actor-0", NodeRole::kActor,
                           "if [ -e " + flag + " ]; then exec sleep 30; else touch " + flag +
                               "; kill -9 $$; fi")});
  ASSERT_TRUE(s.Start().ok());
  Supervisor::Outcome outcome;
  for (int k = 0; k < 200 && !outcome.over; ++k) {
    outcome = s.Poll();
    usleep(50000);
  }
  ASSERT_TRUE(outcome.over);
  EXPECT_FALSE(outcome.failed);
  EXPECT_EQ(outcome.node, "learner");
  EXPECT_EQ(s.restarts("actor-0"), 1);
  EXPECT_EQ(s.restarts("learner"), 0);
  s.Stop();  // the restarted actor is stopped too
  std::ifstream log(run_.dir + "/logs/learner.log");
  EXPECT_TRUE(log.good());  // each node's output goes to its log
}

TEST_F(SupervisorProcessTest, AnyOtherNodeEndingFailsTheRun) {
  Supervisor s(run_, {Node("learner", NodeRole::kLearner, "exec sleep 30"),
                      Node("embedder", NodeRole::kEmbedder, "exit 4")});
  ASSERT_TRUE(s.Start().ok());
  Supervisor::Outcome outcome;
  for (int k = 0; k < 200 && !outcome.over; ++k) {
    outcome = s.Poll();
    usleep(20000);
  }
  EXPECT_TRUE(outcome.failed);
  EXPECT_EQ(outcome.node, "embedder");
  EXPECT_EQ(outcome.exit_status, 4);
}

}  // namespace
}  // namespace clrvis::cli
