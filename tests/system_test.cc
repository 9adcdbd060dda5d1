// The whole system as a user runs it: `clrvis run` starts the learner, embedder, labeler and
// actors as separate processes over real Fast DDS, on a short Reacher config. Tests: a run
// finishes with its folder written; an actor killed with SIGKILL mid-run is restarted and the
// run goes on; the states an actor on another host owed when it died are asked of the others;
// a learner killed with SIGKILL stops the run, and `clrvis run --resume`
// continues it with every acknowledged ranking; Ctrl-C stops every node and leaves neither
// processes nor shared-memory files behind.
#include <dirent.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "core/dds/endpoint.h"
#include "tests/support/subprocess.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;

std::vector<std::string> Lines(const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// pids of processes whose command line contains every one of `words`
std::vector<pid_t> FindProcesses(const std::vector<std::string>& words) {
  std::vector<pid_t> pids;
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return pids;
  while (dirent* e = readdir(proc)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0 || pid == getpid()) continue;
    std::string cmdline = ReadFile("/proc/" + std::string(e->d_name) + "/cmdline");
    for (char& c : cmdline) {
      if (c == '\0') c = ' ';
    }
    bool all = !cmdline.empty();
    for (const auto& w : words) all = all && cmdline.find(w) != std::string::npos;
    if (all) pids.push_back(pid);
  }
  closedir(proc);
  return pids;
}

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

class SystemTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = ::testing::TempDir() + "/system_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    run_dir_ = base_ + "/run";
    config_ = base_ + ".yaml";
    std::system(("rm -rf " + base_ + " && mkdir -p " + base_).c_str());
  }
  // a short CLRVis run on Reacher: `rounds` rounds of `interval` PPO steps, `states` states
  // each; the shipped config's env and ppo sections
  void WriteConfig(int rounds, int interval, int actors, int states = 300) {
    std::ofstream(config_) << testing::ShippedConfigSections("reacher", {"env", "ppo"})
                           << "learner: {feedback_interval: " << interval << ", rounds: " << rounds
                           << ", states_per_round: " << states << "}\n"
                           << "actors: {count: " << actors << "}\n"
                           << "reward_model: {initial_steps: 200, steps_per_iteration: 100}\n"
                           << "embedder: {min_frames: 100, encoder: {steps: 10}}\n"
                           << "labeler: {kind: simulated}\n"
                           << "dds: {domain_id: " << domain_ << "}\n";
  }
  // `clrvis run ARGS`, its output in base_/launcher.log
  testing::Subprocess Launch(const std::string& args) {
    auto p = testing::StartClrvis("run " + args + " --status-every 1", base_ + "/launcher.log");
    EXPECT_TRUE(p.has_value());
    return std::move(*p);
  }
  // waits until the learner's log has `text`
  bool WaitForLog(const std::string& text, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (ReadFile(run_dir_ + "/logs/learner.log").find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(100ms);
    }
    return false;
  }
  std::string launcher_log() { return ReadFile(base_ + "/launcher.log"); }

  std::string base_, run_dir_, config_;
  int domain_ = testing::UniqueDomainId() + 20;
};

TEST_F(SystemTest, ARunFinishesAndWritesItsFolder) {
  WriteConfig(/*rounds=*/3, /*interval=*/10240, /*actors=*/2);
  auto run = Launch(config_ + " --out " + run_dir_);
  ASSERT_EQ(run.Wait(240s), std::optional<int>(0)) << launcher_log();
  const auto metrics = Lines(run_dir_ + "/metrics.csv");
  ASSERT_EQ(metrics.size(), 4u) << ReadFile(run_dir_ + "/metrics.csv");
  EXPECT_EQ(metrics[0].rfind("round,human_seconds,env_steps,oracle_return", 0), 0u);
  EXPECT_EQ(metrics[1].rfind("0,45.000,10240,", 0), 0u) << metrics[1];
  EXPECT_EQ(metrics[3].rfind("2,135.000,30720,", 0), 0u) << metrics[3];
  EXPECT_EQ(Lines(run_dir_ + "/curve.csv").size(), 61u);  // header + 30720 / 512 updates
  for (const char* f : {"config.yaml", "launch.json", "comparisons.log", "learner.ckpt",
                        "logs/learner.log", "logs/embedder.log", "logs/labeler.log",
                        "logs/actor-0.log", "logs/actor-1.log"}) {
    EXPECT_EQ(access((run_dir_ + "/" + f).c_str(), F_OK), 0) << f;
  }
  // both actors sampled states and stepped rollouts; nothing was dropped as malformed
  EXPECT_NE(ReadFile(run_dir_ + "/logs/learner.log").find("0 malformed), frames 900 (0 stale, 0 "
                                                      "malformed)"),
            std::string::npos)
      << ReadFile(run_dir_ + "/logs/learner.log");
  EXPECT_TRUE(FindProcesses({run_dir_}).empty());
}

TEST_F(SystemTest, AKilledActorIsRestartedAndTheRunGoesOn) {
  // two more rounds after the kill: time for the restarted actor to start and be discovered
  // even on a loaded machine (with one it sometimes came back after the last update)
  WriteConfig(/*rounds=*/3, /*interval=*/51200, /*actors=*/2);
  auto run = Launch(config_ + " --out " + run_dir_);
  ASSERT_TRUE(WaitForLog("round 0: reward model fitted", 120s)) << launcher_log();
  std::this_thread::sleep_for(500ms);  // mid-rollout
  const auto actor = FindProcesses({run_dir_, "--id actor-0"});
  ASSERT_EQ(actor.size(), 1u);
  kill(actor[0], SIGKILL);
  ASSERT_EQ(run.Wait(240s), std::optional<int>(0)) << launcher_log();
  EXPECT_NE(launcher_log().find("actor-0 stopped (killed by signal 9"), std::string::npos)
      << launcher_log();
  // the restarted actor took the newest weights and contributed again
  const std::string log = ReadFile(run_dir_ + "/logs/actor-0.log");
  const size_t second = log.find("actor-0: running", log.find("actor-0: running") + 1);
  ASSERT_NE(second, std::string::npos) << log;
  const size_t stop = log.find("stopping after ", second);
  ASSERT_NE(stop, std::string::npos) << log;
  EXPECT_GT(std::atol(log.c_str() + stop + 15), 0) << log.substr(stop);
  EXPECT_EQ(Lines(run_dir_ + "/metrics.csv").size(), 4u);
}

// An actor on another host dies while sampling a round and nobody starts it again: the learner
// asks the live actor for the states it still owed, so the round's map has all its states and
// does not wait for the embedder's round timeout.
TEST_F(SystemTest, AnActorLostMidRoundHasItsStatesAskedOfTheOthers) {
  WriteConfig(/*rounds=*/3, /*interval=*/10240, /*actors=*/1, /*states=*/1000);
  const std::string partition = "lost-" + std::to_string(getpid());
  auto run = Launch(config_ + " --out " + run_dir_ + " --partition " + partition);
  auto remote = testing::StartClrvis(
      "actor --config " + config_ + " --partition " + partition + " --id remote-1 --index 1",
      base_ + "/remote.log");
  ASSERT_TRUE(remote.has_value());
  ASSERT_TRUE(WaitForLog("asked 2 actor(s) for 1000 states", 180s)) << launcher_log();
  remote->Signal(SIGKILL);  // mid-sampling: its share is 500 states
  ASSERT_EQ(run.Wait(240s), std::optional<int>(0)) << launcher_log();
  const std::string log = ReadFile(run_dir_ + "/logs/learner.log");
  EXPECT_NE(log.find(": remote-1 went quiet after "), std::string::npos) << log;
  EXPECT_NE(log.find("asked 1 actor(s) for the "), std::string::npos) << log;
  for (const char* map : {"round_000.csv", "round_001.csv", "round_002.csv"}) {
    const std::string csv = ReadFile(run_dir_ + "/maps/" + map);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1001) << map;  // header + every state
  }
  const std::string embedder = ReadFile(run_dir_ + "/logs/embedder.log");
  EXPECT_EQ(embedder.find("timed out"), std::string::npos) << embedder;
}

TEST_F(SystemTest, AKilledLearnerResumesWithEveryAcknowledgedRanking) {
  WriteConfig(/*rounds=*/3, /*interval=*/25600, /*actors=*/1);
  auto run = Launch(config_ + " --out " + run_dir_);
  ASSERT_TRUE(WaitForLog("round 1: reward model fitted", 180s)) << launcher_log();
  const auto learner = FindProcesses({run_dir_, " learner "});
  ASSERT_EQ(learner.size(), 1u);
  kill(learner[0], SIGKILL);
  EXPECT_EQ(run.Wait(60s), std::optional<int>(1));
  EXPECT_NE(launcher_log().find("clrvis run --resume " + run_dir_), std::string::npos)
      << launcher_log();
  EXPECT_TRUE(FindProcesses({run_dir_}).empty());

  auto resumed = Launch("--resume " + run_dir_);
  ASSERT_EQ(resumed.Wait(240s), std::optional<int>(0)) << launcher_log();
  const std::string log = ReadFile(run_dir_ + "/logs/learner.log");
  EXPECT_NE(log.find("learner: resumed " + run_dir_ + " at round 1"), std::string::npos) << log;
  // three rounds, each ranked exactly once: the ranking of round 1 acknowledged before the
  // kill was not asked for again
  const auto metrics = Lines(run_dir_ + "/metrics.csv");
  ASSERT_EQ(metrics.size(), 4u) << ReadFile(run_dir_ + "/metrics.csv");
  EXPECT_EQ(metrics[3].rfind("2,135.000,76800,", 0), 0u) << metrics[3];
  EXPECT_NE(metrics[3].find(",3,0,"), std::string::npos) << metrics[3];  // 3 rankings
  EXPECT_EQ(log.find("round 1: asked", log.find("learner: resumed")), std::string::npos) << log;
}

// A stranger on the run's partition sends malformed and stale samples of every topic the
// learner reads: each is counted and dropped, and the run finishes as if they never came.
TEST_F(SystemTest, MalformedAndStaleSamplesAreCountedAndDropped) {
  WriteConfig(/*rounds=*/2, /*interval=*/10240, /*actors=*/1);
  const int domain = testing::UniqueDomainId() + 24;
  const std::string partition = "stranger-" + std::to_string(getpid());
  auto run = Launch(config_ + " --out " + run_dir_ + " --domain " + std::to_string(domain) +
                    " --partition " + partition);
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.partition = partition;
  auto participant = std::move(dds::Participant::Create(o)).value();
  auto chunks = std::move(dds::Writer<msg::RolloutChunk>::Create(participant.get())).value();
  auto frames = std::move(dds::Writer<msg::LabelFrame>::Create(participant.get())).value();
  auto rankings = std::move(dds::Writer<msg::ClusterRanking>::Create(participant.get())).value();
  ASSERT_TRUE(WaitForLog("round 0: asked", 120s)) << launcher_log();
  ASSERT_TRUE(chunks->WaitForReaders(1, 30s).ok());
  msg::RolloutChunk c;
  c.actor_id("stranger");
  c.obs_dim(11);
  c.act_dim(2);
  c.steps(10);
  c.policy_version(1);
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
  c.policy_version(1000000);
  ASSERT_TRUE(chunks->Write(c).ok());  // weights never published
  c.policy_version(0);
  ASSERT_TRUE(chunks->Write(c).ok());  // older than the current parameters
  msg::LabelFrame f;
  f.iteration(0);
  f.state_id(42);
  f.state(std::vector<float>(11, NAN));
  ASSERT_TRUE(frames->Write(f).ok());
  f.state(std::vector<float>(3, 0.f));
  ASSERT_TRUE(frames->Write(f).ok());
  msg::ClusterRanking r;
  r.iteration(0);
  r.labeler_id("stranger");
  r.labeler_kind("human");
  r.clusters({msg::RankedCluster()});  // one empty cluster
  r.human_seconds(1);
  ASSERT_TRUE(rankings->Write(r).ok());
  ASSERT_TRUE(chunks->WaitForAcknowledgments(10s).ok());
  ASSERT_TRUE(frames->WaitForAcknowledgments(10s).ok());
  ASSERT_TRUE(rankings->WaitForAcknowledgments(10s).ok());

  ASSERT_EQ(run.Wait(240s), std::optional<int>(0)) << launcher_log();
  const std::string log = ReadFile(run_dir_ + "/logs/learner.log");
  EXPECT_NE(log.find("1 stale, 3 malformed), frames"), std::string::npos) << log;
  EXPECT_NE(log.find("(0 stale, 2 malformed), feedback 0 stale, 1 malformed"), std::string::npos)
      << log;
  EXPECT_NE(log.find("learner: finished at round 1"), std::string::npos) << log;
  const auto metrics = Lines(run_dir_ + "/metrics.csv");
  ASSERT_EQ(metrics.size(), 3u);
  EXPECT_EQ(metrics[2].rfind("1,90.000,20480,", 0), 0u) << metrics[2];
}

// SERIAL: it compares /dev/shm before and after, which parallel tests would change
TEST_F(SystemTest, CtrlCStopsEveryNodeAndLeavesNothingBehind) {
  const std::set<std::string> shm_before = ShmFiles();
  WriteConfig(/*rounds=*/4, /*interval=*/512000, /*actors=*/2);
  auto run = Launch(config_ + " --out " + run_dir_);
  ASSERT_TRUE(WaitForLog("round 0: reward model fitted", 120s)) << launcher_log();
  // the launcher, the learner, embedder, labeler and 2 actors
  EXPECT_EQ(FindProcesses({run_dir_}).size(), 6u);
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(60s), std::optional<int>(130)) << launcher_log();
  EXPECT_TRUE(FindProcesses({run_dir_}).empty());
  // no segment of this run's domain is left (Fast DDS names a port's segment after the port:
  // 7400 + 250 * domain + offset); other names may change as Fast DDS sweeps dead processes'
  std::vector<std::string> left;
  for (const std::string& f : ShmFiles()) {
    if (shm_before.count(f) != 0 || f.rfind("fastrtps_port", 0) != 0) continue;
    const int port = std::atoi(f.c_str() + 13);
    if (port >= 7400 + 250 * domain_ && port < 7650 + 250 * domain_) left.push_back(f);
  }
  EXPECT_TRUE(left.empty()) << left.size() << " segments left, the first " << left[0];
  EXPECT_NE(ReadFile(run_dir_ + "/logs/learner.log").find("learner: stopped at round 0"),
            std::string::npos);
}

}  // namespace
}  // namespace clrvis
