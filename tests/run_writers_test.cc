// Without DDS Security, a run's nodes still take samples only from the run's writers of each
// topic (core/dds/run_identity.h): `clrvis run` of a short Reacher config, while three strangers
// publish the hostile samples of tests/support/hostile.h into its domain and partition for the
// whole run: one with no run id, one of another run (as its learner), and one with the run's id
// but the launcher's role (which publishes nothing). Their samples reach the nodes (they are
// counted as foreign) and nothing comes of them: the run finishes and computes the same bytes
// as an undisturbed one. (A node of the run's own roles that misbehaves is not a stranger: an
// actor that takes slots and never delivers them is the lost-actor case of repeat_test.)
#include <gtest/gtest.h>

#include <fstream>

#include "deploy/run/run_compare.h"
#include "tests/support/hostile.h"
#include "tests/support/processes.h"
#include "tests/support/status_watch.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::CounterOf;
using testing::ReadFile;

class RunWritersTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = ::testing::TempDir() + "/run_writers_" + std::to_string(getpid());
    std::system(("rm -rf " + base_ + " && mkdir -p " + base_).c_str());
    testing::ShortRun run;
    run.domain = domain_;
    std::ofstream(base_ + "/config.yaml") << testing::ShortRunConfig(run);
  }
  void TearDown() override {
    if (!HasFailure()) std::system(("rm -rf " + base_).c_str());
  }
  std::string Log(const std::string& name) const { return base_ + "/" + name + ".log"; }
  std::string Dir(const std::string& name) const { return base_ + "/" + name; }
  std::string Partition(const std::string& name) const { return partition_ + "-" + name; }
  ChildProcess StartRun(const std::string& name) {
    auto p = testing::StartClrvis("run " + base_ + "/config.yaml --out " + Dir(name) +
                                      " --partition " + Partition(name) + " --status-every 2",
                                  Log(name));
    EXPECT_TRUE(p.has_value());
    return std::move(*p);
  }
  std::unique_ptr<testing::HostileStranger> Stranger(const std::string& partition,
                                                     const std::string& run_id,
                                                     const std::string& role) {
    dds::ParticipantOptions o;
    o.domain_id = domain_;
    o.partition = partition;
    o.name = "stranger";
    o.loopback_only = true;
    o.run_id = run_id;
    o.identity = role;
    return testing::HostileStranger::Create(o);
  }
  NodeReport Status(const std::string& run, const std::string& node) {
    return testing::StatusFile(Dir(run) + "/logs/" + node + ".status.json");
  }

  std::string base_;
  const int domain_ = testing::UniqueDomainId() + 43;  // at most 232
  const std::string partition_ = testing::UniquePartition();
};

TEST_F(RunWritersTest, StrangersSamplesReachTheNodesAndChangeNothing) {
  ChildProcess a = StartRun("a");
  ASSERT_EQ(a.Wait(300s), std::optional<int>(0)) << ReadFile(Log("a"));
  for (const char* node : {"learner", "embedder", "labeler", "actor-0"}) {
    EXPECT_EQ(CounterOf(Status("a", node), "foreign_samples"), 0) << node;
  }

  ChildProcess b = StartRun("b");
  const std::string run_id = testing::RunIdOf(Dir("b"));
  ASSERT_EQ(run_id.size(), 14u);
  std::string other_run = run_id;
  other_run[0] = other_run[0] == '0' ? '1' : '0';
  std::vector<std::unique_ptr<testing::HostileStranger>> strangers;
  strangers.push_back(Stranger(Partition("b"), "", "stranger"));
  strangers.push_back(Stranger(Partition("b"), other_run, "learner"));
  strangers.push_back(Stranger(Partition("b"), run_id, "launcher"));
  for (const auto& s : strangers) ASSERT_TRUE(s);
  ASSERT_EQ(testing::PublishUntilExit(strangers, &b, 300s), std::optional<int>(0))
      << ReadFile(Log("b"));
  for (const auto& s : strangers) EXPECT_GT(s->max_matched(), 0);  // they did reach the run

  // every node took foreign samples off the wire, and dropped them
  for (const char* node : {"learner", "embedder", "labeler", "actor-0"}) {
    EXPECT_GT(CounterOf(Status("b", node), "foreign_samples"), 0) << node;
  }
  const NodeReport learner = Status("b", "learner");
  for (const char* c : {"stale_chunks", "malformed_chunks", "stale_frames", "malformed_frames",
                        "stale_feedback", "malformed_feedback"}) {
    EXPECT_EQ(CounterOf(learner, c), 0) << c;
  }
  EXPECT_EQ(CounterOf(learner, "finished"), 1);
  EXPECT_EQ(CounterOf(Status("b", "actor-0"), "stale_weights"), 0);
  std::vector<std::string> compared;
  const auto d = cli::FirstDifference(Dir("a"), Dir("b"), &compared);
  EXPECT_FALSE(d.has_value()) << d->Describe();
  EXPECT_EQ(compared.size(), 7u);  // curve, metrics, dataset, both checkpoints, both maps
}

}  // namespace
}  // namespace clrvis
