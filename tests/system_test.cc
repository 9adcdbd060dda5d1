// The whole system as a user runs it: `clrvis run` starts the learner, embedder, labeler and
// actors as separate processes over real Fast DDS, on a short Reacher config. Tests: a run
// finishes with its folder written; the run's one actor killed with SIGKILL mid-run is
// restarted and the run goes on through it; a learner killed with SIGKILL stops the run, and
// `clrvis run --resume` continues it with every acknowledged ranking; a stranger's malformed and
// stale samples are counted and dropped; Ctrl-C stops every node and leaves neither processes nor
// shared-memory files behind, and so does a SIGKILL of each node kind (that the runs' bytes are the
// same through all of this is tests/repeat_test.cc's). The tests follow the run by the nodes'
// NodeStatus and check what they did by the status files they leave (RUN/logs/NODE.status.json) and
// the run's CSVs, never by their logs' wording.
#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "core/dds/endpoint.h"
#include "core/dds/rollout_msg.h"
#include "tests/support/processes.h"
#include "tests/support/status_watch.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::CounterOf;
using testing::FindProcesses;
using testing::ReadFile;
using testing::StatusFile;

std::set<std::string> ShmFiles() {
  std::set<std::string> files;
  DIR* dir = opendir("/dev/shm");
  if (dir == nullptr) return files;
  while (dirent* e = readdir(dir)) {
    if (std::string(e->d_name).rfind("fastrtps", 0) == 0) files.insert(e->d_name);
  }
  closedir(dir);
  return files;
}

// The /dev/shm lock files ("..._el") that process `pid` holds (flock, per /proc/locks): one per
// segment and port its participant owns.
std::set<std::string> ShmLocksOf(pid_t pid) {
  std::set<unsigned long> inodes;
  std::istringstream locks(ReadFile("/proc/locks"));
  for (std::string line; std::getline(locks, line);) {
    std::istringstream fields(line);
    std::string number, kind, mode, access, device;
    long owner = 0;
    if (!(fields >> number >> kind >> mode >> access >> owner >> device)) continue;
    const size_t colon = device.rfind(':');
    if (kind == "FLOCK" && owner == pid && colon != std::string::npos) {
      inodes.insert(std::stoul(device.substr(colon + 1)));
    }
  }
  std::set<std::string> held;
  for (const std::string& f : ShmFiles()) {
    struct stat st;
    const bool lock = f.size() > 3 && f.compare(f.size() - 3, 3, "_el") == 0;
    if (lock && stat(("/dev/shm/" + f).c_str(), &st) == 0 && inodes.count(st.st_ino) != 0) {
      held.insert(f);
    }
  }
  return held;
}

// Lock files not in `before` that no living process holds: what a dead participant left.
std::vector<std::string> DeadLocksSince(const std::set<std::string>& before) {
  std::vector<std::string> dead;
  for (const std::string& f : ShmFiles()) {
    if (before.count(f) != 0 || f.size() < 3 || f.compare(f.size() - 3, 3, "_el") != 0) continue;
    const int fd = open(("/dev/shm/" + f).c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) dead.push_back(f);
    close(fd);
  }
  return dead;
}

class SystemTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');  // a parameterised test's "Name/0"
    base_ = ::testing::TempDir() + "/system_" + std::to_string(getpid()) + "_" + name;
    run_dir_ = base_ + "/run";
    config_ = base_ + ".yaml";
    std::system(("rm -rf " + base_ + " && mkdir -p " + base_).c_str());
  }
  // a short CLRVis run on Reacher: `rounds` rounds of `interval` PPO steps, `states` states
  // each; the shipped config's env and ppo sections
  void WriteConfig(int rounds, int interval, int actors) {
    testing::ShortRun run;
    run.rounds = rounds;
    run.interval = interval;
    run.actors = actors;
    run.domain = domain_;
    std::ofstream(config_) << testing::ShortRunConfig(run);
  }
  // `clrvis run ARGS` on the test's partition, its output in base_/launcher.log
  ChildProcess Launch(const std::string& args) {
    return testing::StartRun(args, base_ + "/launcher.log");
  }
  // waits until the learner's counter `name` reaches `value`
  bool WaitForLearner(const std::string& name, uint64_t value, std::chrono::seconds timeout) {
    return watch_->WaitForCounter("learner", name, value, timeout);
  }
  // the status file a node of the run left
  NodeReport Status(const std::string& node) {
    return StatusFile(run_dir_ + "/logs/" + node + ".status.json");
  }
  std::string launcher_log() { return ReadFile(base_ + "/launcher.log"); }

  std::string base_, run_dir_, config_;  // base_ is one folder per test (and parameter)
  int domain_ = testing::UniqueDomainId() + 20;
  std::string partition_ = testing::UniquePartition();
  // the test's own participant: gone before a test counts shared-memory segments
  std::unique_ptr<testing::StatusWatch> watch_ =
      std::make_unique<testing::StatusWatch>(domain_, partition_);
};

TEST_F(SystemTest, ARunFinishesAndWritesItsFolder) {
  WriteConfig(/*rounds=*/3, /*interval=*/10240, /*actors=*/2);
  auto run = Launch(config_ + " --out " + run_dir_);
  ASSERT_EQ(run.Wait(240s), std::optional<int>(0)) << launcher_log();
  const auto metrics = testing::ReadLines(run_dir_ + "/metrics.csv");
  ASSERT_EQ(metrics.size(), 4u) << ReadFile(run_dir_ + "/metrics.csv");
  EXPECT_EQ(metrics[0].rfind("round,human_seconds,env_steps,oracle_return", 0), 0u);
  EXPECT_EQ(metrics[1].rfind("0,45.000,10240,", 0), 0u) << metrics[1];
  EXPECT_EQ(metrics[3].rfind("2,135.000,30720,", 0), 0u) << metrics[3];
  EXPECT_EQ(testing::ReadLines(run_dir_ + "/curve.csv").size(),
            61u);  // header + 30720 / 512 updates
  for (const char* f : {"config.yaml", "launch.json", "repeat.json", "comparisons.log",
                        "learner.ckpt", "learner.session", "embedder.ckpt", "curve_wall.csv",
                        "metrics_wall.csv", "logs/learner.log", "logs/embedder.log",
                        "logs/labeler.log", "logs/actor-0.log", "logs/actor-1.log"}) {
    EXPECT_EQ(access((run_dir_ + "/" + f).c_str(), F_OK), 0) << f;
  }
  // the actors' frames of three rounds reached the learner; nothing was dropped as malformed
  const NodeReport learner = Status("learner");
  EXPECT_EQ(CounterOf(learner, "finished"), 1);
  EXPECT_EQ(CounterOf(learner, "frames"), 900);
  EXPECT_EQ(CounterOf(learner, "stale_frames"), 0);
  EXPECT_EQ(CounterOf(learner, "malformed_frames"), 0);
  EXPECT_EQ(CounterOf(learner, "malformed_chunks"), 0);
  for (const char* actor : {"actor-0", "actor-1"}) {
    EXPECT_GT(CounterOf(Status(actor), "steps"), 0) << actor;
    EXPECT_EQ(CounterOf(Status(actor), "learner_finished"), 1) << actor;
  }
  EXPECT_TRUE(FindProcesses({run_dir_}).empty());
}

TEST_F(SystemTest, AKilledActorIsRestartedAndTheRunGoesOn) {
  // the run's one actor, killed in round 1: the run can go on only through the restarted one,
  // however long its restart takes (with a second actor left running, on a loaded machine that
  // one once finished the run alone before actor-0 was back — while the restarted actor never
  // got the policy: core/dds/rtps_ports.h)
  WriteConfig(/*rounds=*/3, /*interval=*/51200, /*actors=*/1);
  auto run = Launch(config_ + " --out " + run_dir_);
  ASSERT_TRUE(WaitForLearner("reward_fits", 1, 120s)) << launcher_log();
  const auto actor = FindProcesses({run_dir_, "--id actor-0"});
  ASSERT_EQ(actor.size(), 1u);
  ASSERT_EQ(kill(actor[0], SIGKILL), 0);
  ASSERT_EQ(run.Wait(240s), std::optional<int>(0)) << launcher_log();
  EXPECT_EQ(CounterOf(Status("launcher"), "restarts.actor-0"), 1) << launcher_log();
  // the restarted actor (whose status file this is) took the newest weights and contributed
  EXPECT_GT(CounterOf(Status("actor-0"), "steps"), 0) << ReadFile(run_dir_ + "/logs/actor-0.log");
  EXPECT_GT(CounterOf(Status("actor-0"), "policy_version"), 1);
  EXPECT_EQ(testing::ReadLines(run_dir_ + "/metrics.csv").size(), 4u);
}

TEST_F(SystemTest, AKilledLearnerResumesWithEveryAcknowledgedRanking) {
  // round 1 trains for seconds (102400 steps): the kill, a status period after its fit, comes
  // while it trains (with 25600 steps it had once finished, checkpointing round 2, first)
  WriteConfig(/*rounds=*/3, /*interval=*/102400, /*actors=*/1);
  auto run = Launch(config_ + " --out " + run_dir_);
  ASSERT_TRUE(WaitForLearner("reward_fits", 2, 180s)) << launcher_log();  // round 1's fit
  const auto learner = FindProcesses({run_dir_, " learner "});
  ASSERT_EQ(learner.size(), 1u);
  kill(learner[0], SIGKILL);
  EXPECT_EQ(run.Wait(60s), std::optional<int>(1));
  const NodeReport launcher = Status("launcher");
  EXPECT_EQ(launcher.health, Health::kDegraded);
  EXPECT_EQ(launcher.detail.rfind("the learner stopped", 0), 0u) << launcher.detail;
  EXPECT_TRUE(FindProcesses({run_dir_}).empty());

  auto resumed = Launch("--resume " + run_dir_);
  ASSERT_EQ(resumed.Wait(240s), std::optional<int>(0)) << launcher_log();
  const NodeReport status = Status("learner");
  EXPECT_EQ(CounterOf(status, "resumed"), 1);
  EXPECT_EQ(CounterOf(status, "resumed_round"), 1);
  // three rounds, each ranked exactly once: the ranking of round 1 acknowledged before the
  // kill was not asked for again (the resumed learner asked for round 2's states only)
  EXPECT_EQ(CounterOf(status, "sample_requests"), 1);
  EXPECT_EQ(CounterOf(status, "rankings"), 3);
  const auto metrics = testing::ReadLines(run_dir_ + "/metrics.csv");
  ASSERT_EQ(metrics.size(), 4u) << ReadFile(run_dir_ + "/metrics.csv");
  EXPECT_EQ(metrics[3].rfind("2,135.000,307200,", 0), 0u) << metrics[3];
  EXPECT_NE(metrics[3].find(",3,0,"), std::string::npos) << metrics[3];  // 3 rankings
}

// A participant of the run sends malformed and stale samples of every topic the learner reads:
// each is counted and dropped, and the run finishes as if they never came.
TEST_F(SystemTest, MalformedAndStaleSamplesAreCountedAndDropped) {
  WriteConfig(/*rounds=*/2, /*interval=*/10240, /*actors=*/1);
  auto run = Launch(config_ + " --out " + run_dir_);
  dds::ParticipantOptions o;
  o.domain_id = domain_;
  o.partition = partition_;
  // a broken node of the run itself (strangers' samples never reach the learner: run_writers_test)
  o.run_id = testing::RunIdOf(run_dir_);
  o.identity = "replayer";  // the one role that may publish chunks, frames and rankings
  ASSERT_FALSE(o.run_id.empty());
  auto participant = std::move(dds::Participant::Create(o)).value();
  auto chunks = std::move(dds::Writer<msg::RolloutChunk>::Create(participant.get())).value();
  auto frames = std::move(dds::Writer<msg::LabelFrame>::Create(participant.get())).value();
  auto rankings = std::move(dds::Writer<msg::ClusterRanking>::Create(participant.get())).value();
  ASSERT_TRUE(WaitForLearner("sample_requests", 1, 120s)) << launcher_log();
  ASSERT_TRUE(chunks->WaitForReaders(1, 30s).ok());
  msg::RolloutChunk c;
  c.actor_id("stranger");
  c.obs_dim(11);
  c.act_dim(2);
  c.steps(10);
  // the first version the learner publishes (of its first session): its current parameters
  const uint64_t current = (uint64_t{1} << 32) + 1;
  c.policy_version(current);
  ASSERT_TRUE(chunks->Write(c).ok());  // sizes do not match its steps
  c.obs(std::vector<float>(110, NAN));
  c.next_obs(std::vector<float>(110, 0.f));
  c.actions(std::vector<float>(20, 0.f));
  c.log_probs(std::vector<float>(10, 0.f));
  c.terminated(std::vector<uint8_t>(10, 0));
  c.truncated(std::vector<uint8_t>(10, 0));
  c.oracle_rewards(std::vector<float>(10, 0.f));
  ASSERT_TRUE(chunks->Write(c).ok());  // not finite
  c.obs(std::vector<float>(110, 0.f));
  SlotState end;  // from here on well-formed in itself: 10 steps of slot 0
  end.steps = 10;
  end.episode = 1;
  end.episode_step = 10;
  end.started = true;
  c.end(ToMessage(end));
  c.policy_version(current + 1000000);
  ASSERT_TRUE(chunks->Write(c).ok());  // weights never published
  c.policy_version(7);
  ASSERT_TRUE(chunks->Write(c).ok());  // older than the current parameters
  msg::LabelFrame f;
  f.round(0);
  f.state_id(42);
  f.state(std::vector<float>(11, NAN));
  ASSERT_TRUE(frames->Write(f).ok());
  f.state(std::vector<float>(3, 0.f));
  ASSERT_TRUE(frames->Write(f).ok());
  msg::ClusterRanking r;
  r.round(0);
  r.labeler_id("stranger");
  r.labeler_kind("human");
  r.clusters({msg::RankedCluster()});  // one empty cluster
  r.human_seconds(1);
  ASSERT_TRUE(rankings->Write(r).ok());
  ASSERT_TRUE(chunks->WaitForAcknowledgments(10s).ok());
  ASSERT_TRUE(frames->WaitForAcknowledgments(10s).ok());
  ASSERT_TRUE(rankings->WaitForAcknowledgments(10s).ok());

  ASSERT_EQ(run.Wait(240s), std::optional<int>(0)) << launcher_log();
  const NodeReport learner = Status("learner");
  EXPECT_EQ(CounterOf(learner, "stale_chunks"), 1);
  EXPECT_EQ(CounterOf(learner, "malformed_chunks"), 3);
  EXPECT_EQ(CounterOf(learner, "stale_frames"), 0);
  EXPECT_EQ(CounterOf(learner, "malformed_frames"), 2);
  EXPECT_EQ(CounterOf(learner, "stale_feedback"), 0);
  EXPECT_EQ(CounterOf(learner, "malformed_feedback"), 1);
  EXPECT_EQ(CounterOf(learner, "finished"), 1);
  EXPECT_EQ(learner.round, 1u);
  const auto metrics = testing::ReadLines(run_dir_ + "/metrics.csv");
  ASSERT_EQ(metrics.size(), 3u);
  EXPECT_EQ(metrics[2].rfind("1,90.000,20480,", 0), 0u) << metrics[2];
}

// SERIAL: it compares /dev/shm before and after, which parallel tests would change
TEST_F(SystemTest, CtrlCStopsEveryNodeAndLeavesNothingBehind) {
  const std::set<std::string> shm_before = ShmFiles();
  WriteConfig(/*rounds=*/4, /*interval=*/512000, /*actors=*/2);
  auto run = Launch(config_ + " --out " + run_dir_);
  ASSERT_TRUE(WaitForLearner("reward_fits", 1, 120s)) << launcher_log();
  // the launcher, the learner, embedder, labeler and 2 actors
  EXPECT_EQ(FindProcesses({run_dir_}).size(), 6u);
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(60s), std::optional<int>(130)) << launcher_log();
  EXPECT_TRUE(FindProcesses({run_dir_}).empty());
  watch_.reset();
  // no segment of this run's domain is left (Fast DDS names a port's segment after the port:
  // 7400 + 250 * domain + offset); other names may change as Fast DDS sweeps dead processes'
  std::vector<std::string> left;
  for (const std::string& f : ShmFiles()) {
    if (shm_before.count(f) != 0 || f.rfind("fastrtps_port", 0) != 0) continue;
    const int port = std::atoi(f.c_str() + 13);
    if (port >= 7400 + 250 * domain_ && port < 7650 + 250 * domain_) left.push_back(f);
  }
  EXPECT_TRUE(left.empty()) << left.size() << " segments left, the first " << left[0];
  const NodeReport learner = Status("learner");
  EXPECT_EQ(CounterOf(learner, "finished"), 0);
  EXPECT_EQ(learner.round, 0u);
  EXPECT_EQ(Status("launcher").detail, "interrupted");
}

// SERIAL: it reads /dev/shm. A node killed with SIGKILL leaves the segment and ports its
// participant owned; the launcher removes its segments before it starts the node again (an
// actor: the replacement takes none of its ports) and everything when the run stops, and
// nothing any node of the run held is left at the end.
class SystemKillTest : public SystemTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(SystemKillTest, AKilledNodeLeavesNoSharedMemoryBehind) {
  const std::string node = GetParam();
  const bool actor = node == "actor-0";
  const std::set<std::string> shm_before = ShmFiles();
  WriteConfig(/*rounds=*/3, /*interval=*/51200, /*actors=*/2);
  auto run = Launch(config_ + " --out " + run_dir_);
  ASSERT_TRUE(WaitForLearner("reward_fits", 1, 120s)) << launcher_log();
  const std::vector<std::string> words = {run_dir_, actor ? "--id actor-0" : " " + node + " "};
  const auto pids = FindProcesses(words);
  ASSERT_EQ(pids.size(), 1u);
  const std::set<std::string> owned = ShmLocksOf(pids[0]);
  ASSERT_FALSE(owned.empty()) << node << " holds no shared-memory lock file";
  kill(pids[0], SIGKILL);
  if (actor) {
    // started again, and what the dead one owned is gone by then
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    std::vector<pid_t> again;
    while (std::chrono::steady_clock::now() < deadline) {
      again = FindProcesses(words);
      if (again.size() == 1 && again[0] != pids[0]) break;
      std::this_thread::sleep_for(100ms);
    }
    ASSERT_EQ(again.size(), 1u) << launcher_log();
    ASSERT_NE(again[0], pids[0]);
    // its replacement took another participant id: none of its ports is one the dead one had
    const std::set<std::string> replacement = ShmLocksOf(again[0]);
    for (const std::string& f : owned) {
      const std::string base = f.substr(0, f.size() - 3);
      if (base.rfind("fastrtps_port", 0) == 0) {
        // kept while the run lives (the others still send to it: core/dds/rtps_ports.h)
        EXPECT_EQ(replacement.count(f), 0u) << f << " was taken again";
        continue;
      }
      EXPECT_NE(access(("/dev/shm/" + f).c_str(), F_OK), 0) << f << " is still there";
      EXPECT_NE(access(("/dev/shm/" + base).c_str(), F_OK), 0) << base << " is still there";
    }
    run.Signal(SIGINT);
    EXPECT_EQ(run.Wait(60s), std::optional<int>(130)) << launcher_log();
  } else {
    EXPECT_EQ(run.Wait(60s), std::optional<int>(1)) << launcher_log();
  }
  EXPECT_TRUE(FindProcesses({run_dir_}).empty());
  watch_.reset();
  for (const std::string& f : owned) {
    EXPECT_NE(access(("/dev/shm/" + f.substr(0, f.size() - 3)).c_str(), F_OK), 0) << f;
  }
  const std::vector<std::string> dead = DeadLocksSince(shm_before);
  EXPECT_TRUE(dead.empty()) << dead.size() << " files of dead participants, the first " << dead[0];
}

INSTANTIATE_TEST_SUITE_P(EachNodeKind, SystemKillTest,
                         ::testing::Values("actor-0", "embedder", "labeler", "learner"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           std::string name = param.param;
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

}  // namespace
}  // namespace clrvis
