// Repeatable runs, as a user makes them: `clrvis run` of one short Reacher config (two CLRVis
// rounds, two actors of two envs: four rollout and sample slots) computes the same bytes
// (deploy/run/run_compare.h: curve.csv, metrics.csv, comparisons.log, learner.ckpt, embedder.ckpt,
// maps/) every time: run again by `clrvis run --check-repeat`; with an actor killed by SIGKILL
// mid-rollout and restarted; with the learner killed by SIGKILL (in training, then in a
// feedback round) and the run resumed each time; and with an actor the run did not start (on
// "another host") lost mid-round, its sample slots taken by the other; and with one that takes
// its slots and never delivers while its status still comes. Each test makes its own
// uninterrupted run to compare with. Not SERIAL: they run beside other tests, under load, where
// the processes' timing differs most from one run to the next.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <thread>

#include "deploy/run/run_compare.h"
#include "deploy/run/run_record.h"
#include "tests/support/processes.h"
#include "tests/support/status_watch.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::CounterOf;
using testing::ReadFile;

class RepeatTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = ::testing::TempDir() + "/repeat_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    config_ = base_ + "/config.yaml";
    std::system(("rm -rf " + base_ + " && mkdir -p " + base_).c_str());
    std::ofstream(config_) << testing::ShippedConfigSections("reacher", {"env", "ppo"})
                           << "learner: {feedback_interval: 10240, rounds: 2, "
                              "states_per_round: 300}\n"
                           << "actors: {count: 2, envs: 2}\n"
                           << "reward_model: {initial_steps: 200, steps_per_round: 100}\n"
                           << "embedder: {min_frames: 100, encoder: {steps: 10}}\n"
                           << "labeler: {kind: simulated}\n"
                           << "dds: {domain_id: " << domain_ << "}\n";
  }
  // `clrvis ARGS` on run RUN's partition (each run its own: a status of run "a" is never
  // taken for one of "b"), its output in base_/NAME.log
  ChildProcess Clrvis(const std::string& args, const std::string& name,
                      const std::string& run = "") {
    auto p = testing::StartClrvis(args + " --partition " + Partition(run.empty() ? name : run),
                                  Log(name));
    EXPECT_TRUE(p.has_value());
    return std::move(*p);
  }
  std::string Partition(const std::string& run) const { return partition_ + "-" + run; }
  std::string Log(const std::string& name) const { return base_ + "/" + name + ".log"; }
  std::string Dir(const std::string& name) const { return base_ + "/" + name; }
  // `clrvis run` of the config into base_/NAME, started
  ChildProcess Start(const std::string& name, const std::string& extra = "") {
    return Clrvis("run " + config_ + " --out " + Dir(name) + " --status-every 2 " + extra, name);
  }
  // ... and to its end
  void RunToEnd(const std::string& name) {
    ChildProcess run = Start(name);
    ASSERT_EQ(run.Wait(300s), std::optional<int>(0)) << ReadFile(Log(name));
  }
  void ExpectTheSameBytes(const std::string& a, const std::string& b) {
    std::vector<std::string> compared;
    const auto d = cli::FirstDifference(Dir(a), Dir(b), &compared);
    EXPECT_FALSE(d.has_value()) << d->Describe();
    // the run's curve, metrics, dataset, both checkpoints and both maps
    EXPECT_EQ(compared.size(), 7u);
  }
  NodeReport Status(const std::string& run, const std::string& node) {
    return testing::StatusFile(Dir(run) + "/logs/" + node + ".status.json");
  }
  bool WaitForLearner(const std::string& counter, uint64_t value) {
    return watch_.WaitForCounter("learner", counter, value, 180s);
  }
  // A reader of run b's SampleRequests, and a wait for the first that `ok` says is the one
  std::unique_ptr<dds::Reader<msg::SampleRequest>> RequestsOfB() {
    return std::move(dds::Reader<msg::SampleRequest>::Create(watch_.participant())).value();
  }
  bool WaitForRequest(dds::Reader<msg::SampleRequest>* requests,
                      const std::function<bool(const msg::SampleRequest&)>& ok) {
    const auto deadline = std::chrono::steady_clock::now() + 180s;
    msg::SampleRequest r;
    while (std::chrono::steady_clock::now() < deadline) {
      if (requests->TakeWithin(1s, &r).ok() && ok(r)) return true;
    }
    return false;
  }
  void KillLearnerOf(const std::string& run) {
    const auto learner = testing::FindProcesses({Dir(run), " learner "});
    ASSERT_EQ(learner.size(), 1u);
    kill(learner[0], SIGKILL);
  }

  std::string base_, config_;
  int domain_ = testing::UniqueDomainId() + 30;
  std::string partition_ = testing::UniquePartition();
  testing::StatusWatch watch_{domain_, Partition("b")};  // the run each test watches
};

// A run repeated by `clrvis run --check-repeat`, which says it computed the same bytes, and
// they are.
TEST_F(RepeatTest, ARunRepeatsAndCheckRepeatSaysSo) {
  RunToEnd("a");
  auto record = cli::ReadRunRecord(Dir("a"));
  ASSERT_TRUE(record.ok()) << record.status().ToString();
  EXPECT_EQ(record->actors, 2);
  EXPECT_EQ(record->envs, 2);
  EXPECT_EQ(record->build.binary.size(), 8u);
  ChildProcess check = Clrvis("run --check-repeat " + Dir("a") + " --out " + Dir("b"), "check");
  ASSERT_EQ(check.Wait(300s), std::optional<int>(0)) << ReadFile(Log("check"));
  EXPECT_NE(ReadFile(Log("check")).find("check-repeat: the same bytes in all 7 files"),
            std::string::npos)
      << ReadFile(Log("check"));
  ExpectTheSameBytes("a", "b");
  // a run that differs is named by its first difference
  std::ofstream(Dir("b") + "/metrics.csv", std::ios::app) << "2,0,0\n";
  const auto d = cli::FirstDifference(Dir("a"), Dir("b"));
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->file, "metrics.csv");
}

TEST_F(RepeatTest, AnActorKilledMidRolloutChangesNoByte) {
  RunToEnd("a");
  ChildProcess run = Start("b");
  ASSERT_TRUE(WaitForLearner("reward_fits", 1)) << ReadFile(Log("b"));
  std::this_thread::sleep_for(700ms);  // mid-rollout
  const auto actor = testing::FindProcesses({Dir("b"), "--id actor-0"});
  ASSERT_EQ(actor.size(), 1u);
  kill(actor[0], SIGKILL);
  ASSERT_EQ(run.Wait(300s), std::optional<int>(0)) << ReadFile(Log("b"));
  EXPECT_EQ(CounterOf(Status("b", "launcher"), "restarts.actor-0"), 1);
  ExpectTheSameBytes("a", "b");
}

// Killed once while training (a rollout half in) and once in the next round's feedback phase,
// resumed each time: the same bytes as the run that never stopped.
TEST_F(RepeatTest, ALearnerKilledTwiceAndResumedChangesNoByte) {
  RunToEnd("a");
  {
    ChildProcess run = Start("b");
    ASSERT_TRUE(WaitForLearner("updates", 3)) << ReadFile(Log("b"));
    KillLearnerOf("b");
    EXPECT_EQ(run.Wait(60s), std::optional<int>(1));
  }
  {
    auto requests = RequestsOfB();
    ChildProcess run = Clrvis("run --resume " + Dir("b") + " --status-every 2", "b");
    // the resumed learner's (session 2's) request of round 1's states, the moment it is sent:
    // the round's sampling, map and ranking take seconds
    ASSERT_TRUE(WaitForRequest(requests.get(), [](const msg::SampleRequest& r) {
      return r.round() == 1 && (r.request() >> 32) == 2;
    })) << ReadFile(Log("b"));
    KillLearnerOf("b");
    EXPECT_EQ(run.Wait(60s), std::optional<int>(1));
  }
  ChildProcess run = Clrvis("run --resume " + Dir("b") + " --status-every 2", "b");
  ASSERT_EQ(run.Wait(300s), std::optional<int>(0)) << ReadFile(Log("b"));
  EXPECT_EQ(CounterOf(Status("b", "learner"), "session"), 3);
  ExpectTheSameBytes("a", "b");
}

// One of the run's two actors is a process the run did not start (on "another host"); it dies
// while sampling round 0 (the test fault die-mid-sample: SIGKILL by its own hand once its first
// sampling episode's frames are written; a kill from outside on seeing the request came, on a
// loaded machine, after the actor had sent all its states) and nobody starts it again: its
// sample slots are given to the other actor, which does the rest of the run alone, and not a
// byte differs from the run whose two actors lived.
TEST_F(RepeatTest, AnActorLostMidRoundHasItsWorkTakenWithoutAByteChanged) {
  RunToEnd("a");
  ChildProcess run = Start("b", "--actors 1 --insecure");  // an actor from "another host"
  setenv("CLRVIS_TEST_FAULTS", "1", 1);                    // for the remote actor alone
  auto remote = Clrvis("actor --config " + config_ + " --id remote-1 --fault die-mid-sample " +
                           "--run-id " + testing::RunIdOf(Dir("b")),
                       "remote", "b");
  unsetenv("CLRVIS_TEST_FAULTS");
  // its slots hold 150 of round 0's 300 states (the learner waited for the run's two actors)
  EXPECT_EQ(remote.Wait(300s), std::optional<int>(128 + SIGKILL)) << ReadFile(Log("remote"));
  ASSERT_EQ(run.Wait(300s), std::optional<int>(0)) << ReadFile(Log("b"));
  const NodeReport learner = Status("b", "learner");
  EXPECT_EQ(CounterOf(learner, "lost_actors"), 1) << ReadFile(Dir("b") + "/logs/learner.log");
  EXPECT_GT(CounterOf(learner, "reasked_states"), 0);
  EXPECT_LE(CounterOf(learner, "reasked_states"), 150);
  EXPECT_EQ(CounterOf(Status("b", "embedder"), "unrepeatable_maps"), 0);
  ExpectTheSameBytes("a", "b");
}

// One of the run's two actors is alive but stuck (the test fault never-deliver: it takes its
// slots and sends nothing, its status coming every second): after its progress deadline the
// learner deals its sample and rollout slots to the other actor, holds it suspect (the learner
// degraded, the actor saying so of itself), and the run ends with the same bytes as the run
// whose two actors worked. Before liveness by progress this run waited for ever.
TEST_F(RepeatTest, AnActorThatTakesItsSlotsAndNeverDeliversChangesNoByte) {
  RunToEnd("a");
  ChildProcess run = Start("b", "--actors 1 --insecure");
  setenv("CLRVIS_TEST_FAULTS", "1", 1);  // for the stuck actor alone
  auto stuck = Clrvis("actor --config " + config_ + " --id remote-1 --fault never-deliver " +
                          "--status-file " + Dir("b") + "/remote-1.status.json --run-id " +
                          testing::RunIdOf(Dir("b")),
                      "remote", "b");
  unsetenv("CLRVIS_TEST_FAULTS");
  ASSERT_EQ(run.Wait(300s), std::optional<int>(0)) << ReadFile(Log("b"));
  const NodeReport learner = Status("b", "learner");
  EXPECT_GE(CounterOf(learner, "overdue_actors"), 1) << ReadFile(Dir("b") + "/logs/learner.log");
  EXPECT_GT(CounterOf(learner, "reasked_states"), 0);
  EXPECT_EQ(CounterOf(learner, "lost_actors"), 0);  // it never went quiet
  EXPECT_EQ(CounterOf(Status("b", "embedder"), "unrepeatable_maps"), 0);
  // the stuck actor heard the learner name it, and stopped when the run was over
  ASSERT_EQ(stuck.Wait(60s), std::optional<int>(0)) << ReadFile(Log("remote"));
  const NodeReport remote = testing::StatusFile(Dir("b") + "/remote-1.status.json");
  EXPECT_GT(CounterOf(remote, "suspected"), 0);
  EXPECT_EQ(CounterOf(remote, "chunks"), 0);
  EXPECT_EQ(CounterOf(remote, "frames"), 0);
  ExpectTheSameBytes("a", "b");
}

}  // namespace
}  // namespace clrvis
