// The cluster as it really is: a short secure run across three test hosts (network namespaces
// on one bridge, tests/support/netns.h): the learner, embedder and labeler on host l (`clrvis
// run --actors 0`), one actor on each of hosts a and b, all with DDS Security (the cross-host
// default), everything started at the same moment. Each test puts one fault on it, on a
// schedule drawn from the try's seed (CLRVIS_CHAOS_TRY, 0 by default) and triggered by the
// run's own progress (its nodes' statuses, read with `clrvis status` on host l):
//   loss5, loss20         5% / 20% of the packets into and out of every host dropped at random
//   slow                  host a's link limited to 2 Mbit/s
//   partition_feedback    host a cut off for 30 s while round 1's states are sampled
//   partition_ppo         ... and for 30 s during PPO
//   stop_KIND             the node (learner, embedder, labeler, actor) frozen with SIGSTOP for
//                         15 s (3x the 5 s progress deadline), then SIGCONT
//   kill_KIND             the node killed with SIGKILL at a seeded moment; the learner's,
//                         embedder's and labeler's runs stop and `clrvis run --resume` goes on,
//                         a killed actor is not started again (its slots go to the other)
//   handshake             nothing but the simultaneous start (bench/chaos_bench tries it 20x)
//   never_deliver         the actor on host a takes its slots and sends nothing of them
// For each: the run finishes, and what it computed (deploy/run/run_compare.h: curves, metrics,
// dataset, checkpoints, maps) is the same bytes as the undisturbed run's (the config on one
// host, cached for the binary). The test prints one "chaos:" line with the fault, the seconds
// it took and the undisturbed run's, which bench/chaos_bench collects; no time is asserted.
// Label `chaos` (minutes each, root only: skipped without it).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "deploy/run/run_compare.h"
#include "tests/support/netns.h"
#include "tests/support/processes.h"
#include "tests/support/reference_run.h"
#include "tests/support/status_watch.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;
using Clock = std::chrono::steady_clock;

int Sh(const std::string& command) { return std::system(command.c_str()); }

std::string Clrvis() { return testing::BuiltProgram("deploy/clrvis"); }

// The run every fault is put on: two rounds, two actors of one env each.
std::string ChaosConfig() {
  testing::ShortRun run;
  run.actors = 2;
  // a round whose feedback is late (a node missed its frames) is asked again sooner than by
  // default: the test's time is bounded
  run.feedback_deadline_s = 45;
  return testing::ShortRunConfig(run);
}

uint64_t ChaosTry() {
  const char* t = std::getenv("CLRVIS_CHAOS_TRY");
  return t == nullptr ? 0 : std::strtoull(t, nullptr, 10);
}

class ChaosTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
    tag_ = std::to_string(getpid() % 10000);
    dir_ = ::testing::TempDir() + "/chaos_" + tag_ + "_" + GetParam();
    Sh("rm -rf " + dir_ + " && mkdir -p " + dir_);
    std::string error;
    auto net = testing::TestNetwork::Create({"l", "a", "b"}, tag_, &error);
    ASSERT_TRUE(net.has_value()) << error;
    net_.emplace(std::move(*net));
    ASSERT_EQ(Sh(Clrvis() + " security init " + dir_ + "/keys > " + dir_ + "/keys.log && " +
                 Clrvis() + " security export " + dir_ + "/keys --identity actor --out " + dir_ +
                 "/actor-keys >> " + dir_ + "/keys.log"),
              0)
        << ReadFile(dir_ + "/keys.log");
    config_ = dir_ + "/config.yaml";
    // (a stalled discovery is given up after the default dds.discovery_deadline_s, 20 s)
    std::ofstream(config_) << ChaosConfig() << "security: {keystore: keys}\n";
    rng_.seed(std::hash<std::string>()(GetParam()) ^ (ChaosTry() * 0x9e3779b97f4a7c15ull));
  }
  void TearDown() override {
    monitor_.reset();
    actors_.clear();
    run_.reset();
    net_.reset();
  }

  std::string Joins() const {
    return " --domain 9 --partition c" + tag_ + " --peers " + net_->Address("l") + " --keystore " +
           dir_ + "/actor-keys";
  }
  // `clrvis run` (or, resuming, `clrvis run --resume`) on host l
  void StartRun(bool resume) {
    const std::string what =
        resume ? "--resume " + dir_ + "/run" : config_ + " --out " + dir_ + "/run";
    auto p = net_->Start("l",
                         Clrvis() + " run " + what + " --actors 0 --domain 9 --partition c" + tag_ +
                             " --peers " + net_->Address("a") + "," + net_->Address("b") +
                             " --status-every 2 --no-dashboard",
                         dir_ + "/launcher.log", /*private_shm=*/false);
    ASSERT_TRUE(p.has_value());
    run_.emplace(std::move(*p));
  }
  void StartActor(const std::string& host, const std::string& extra = "") {
    const std::string id = "remote-" + host;
    auto p = net_->Start(host,
                         "env CLRVIS_TEST_FAULTS=1 " + Clrvis() + " actor --config " + config_ +
                             Joins() + " --id " + id + " --status-file " + dir_ + "/" + id +
                             ".status.json" + extra,
                         dir_ + "/" + id + ".log");
    ASSERT_TRUE(p.has_value());
    actors_.push_back(std::move(*p));
  }
  // `clrvis status RUN --json --every 1` on host l (once the run wrote its session.json),
  // writing the nodes it hears to base/status.jsonl, a line a second
  void StartMonitor() {
    monitor_.reset();
    const std::string session = dir_ + "/run/session.json";
    const auto deadline = Clock::now() + 120s;
    while (access(session.c_str(), F_OK) != 0 && Clock::now() < deadline) {
      std::this_thread::sleep_for(100ms);  // polling for a file, not ordering by time
    }
    auto p = net_->Start("l", Clrvis() + " status " + dir_ + "/run --json --every 1",
                         dir_ + "/status.jsonl", /*private_shm=*/false);
    ASSERT_TRUE(p.has_value());
    monitor_.emplace(std::move(*p));
  }
  // the run's nodes as the monitor last heard them: node id -> its JSON
  std::map<std::string, nlohmann::json> Nodes() {
    const std::vector<std::string> lines = testing::ReadLines(dir_ + "/status.jsonl");
    std::map<std::string, nlohmann::json> nodes;
    for (auto line = lines.rbegin(); line != lines.rend(); ++line) {
      const auto parsed = nlohmann::json::parse(*line, nullptr, false);
      if (!parsed.is_array()) continue;  // a line still being written
      for (const auto& n : parsed) {
        if (n.contains("node_id")) nodes[n["node_id"].get<std::string>()] = n;
      }
      break;
    }
    return nodes;
  }
  // waits until the learner's counter reaches `value` (false if the run ended first)
  bool WaitForLearner(const std::string& counter, uint64_t value) {
    const auto deadline = Clock::now() + 600s;
    while (Clock::now() < deadline && !run_->Poll().has_value()) {
      auto nodes = Nodes();
      const auto l = nodes.find("learner");
      if (l != nodes.end() && l->second["counters"].value(counter, uint64_t{0}) >= value) {
        return true;
      }
      std::this_thread::sleep_for(200ms);  // the monitor's next line
    }
    return false;
  }
  // Waits until the learner has made `n` PPO updates: rows of the run's curve.csv, which it
  // writes as each update ends (the monitor's status, once a second, can miss a whole round's
  // training: a round of 20 updates takes about a second); false if the run ended first.
  bool WaitForUpdates(int n) {
    const std::string curve = dir_ + "/run/curve.csv";
    const auto deadline = Clock::now() + 600s;
    while (Clock::now() < deadline && !run_->Poll().has_value()) {
      const std::vector<std::string> rows = testing::ReadLines(curve);
      if (static_cast<int>(rows.size()) >= n + 1) return true;  // the header, then n updates
      std::this_thread::sleep_for(20ms);                        // the file's next row
    }
    return false;
  }
  // pids of the run's node `words` (e.g. " learner ", "--id remote-a")
  std::vector<pid_t> NodeProcesses(const std::string& words) {
    return testing::FindProcesses({dir_, words});
  }
  void Signal(const std::string& words, int signal) {
    for (pid_t p : NodeProcesses(words)) kill(p, signal);
  }
  static std::string WordsOf(const std::string& kind) {
    return kind == "actor" ? "--id remote-a" : " " + kind + " --config";
  }
  int Draw(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  // Puts the test's fault on the running run; false if it could not.
  void Disturb() {
    const std::string fault = GetParam();
    if (fault == "loss5" || fault == "loss20") {
      const double p = fault == "loss5" ? 0.05 : 0.20;
      for (const char* h : {"l", "a", "b"}) ASSERT_TRUE(net_->Loss(h, p));
    } else if (fault == "slow") {
      ASSERT_TRUE(net_->Slow("a", 2000));
    } else if (fault == "partition_feedback" || fault == "partition_ppo") {
      // round 1's request (the second) while it is sampled, or a seeded update of round 0's
      const bool feedback = fault == "partition_feedback";
      ASSERT_TRUE(feedback ? WaitForLearner("sample_requests", 2) : WaitForUpdates(Draw(1, 12)));
      ASSERT_TRUE(net_->Partition("a", true));
      std::this_thread::sleep_for(30s);  // the fault's duration: a partition of 30 s
      ASSERT_TRUE(net_->Partition("a", false));
    } else if (fault.rfind("stop_", 0) == 0) {
      ASSERT_TRUE(WaitForUpdates(Draw(1, 25)));
      const std::string words = WordsOf(fault.substr(5));
      ASSERT_FALSE(NodeProcesses(words).empty()) << words;
      Signal(words, SIGSTOP);
      std::this_thread::sleep_for(15s);  // the fault's duration: 3x the progress deadline
      Signal(words, SIGCONT);
    } else if (fault.rfind("kill_", 0) == 0) {
      const std::string kind = fault.substr(5);
      ASSERT_TRUE(WaitForUpdates(Draw(1, 25)));
      ASSERT_FALSE(NodeProcesses(WordsOf(kind)).empty()) << WordsOf(kind);
      Signal(WordsOf(kind), SIGKILL);
      if (kind != "actor") {
        // the run stops, saying why, and resumed it goes on; or it finished first (the node
        // killed after its last work, the learner done before the launcher saw the death)
        const std::optional<int> code = run_->Wait(120s);
        ASSERT_TRUE(code == 1 || code == 0) << ReadFile(dir_ + "/launcher.log");
        if (code == 1) {
          StartRun(/*resume=*/true);
          StartMonitor();
        }
      }
    }
  }

  std::string tag_, dir_, config_;
  std::optional<testing::TestNetwork> net_;
  std::optional<ChildProcess> run_, monitor_;
  std::vector<ChildProcess> actors_;
  std::mt19937_64 rng_;
};

TEST_P(ChaosTest, TheRunFinishesWithTheUndisturbedRunsBytes) {
  const testing::ReferenceRun reference = testing::CachedRun("chaos", ChaosConfig());
  ASSERT_TRUE(reference.ok);
  const std::string& undisturbed = reference.dir;
  const double undisturbed_s = reference.seconds;
  const std::string fault = GetParam();
  const auto start = Clock::now();
  // everything at once: the run and both actors (the handshake case, in every test)
  StartRun(/*resume=*/false);
  StartActor("a", fault == "never_deliver" ? " --fault never-deliver" : "");
  StartActor("b");
  StartMonitor();
  Disturb();
  ASSERT_EQ(run_->Wait(900s), std::optional<int>(0)) << ReadFile(dir_ + "/launcher.log");
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const auto difference = cli::FirstDifference(undisturbed, dir_ + "/run");
  EXPECT_FALSE(difference.has_value()) << difference->Describe();
  std::printf("chaos: %s try %llu: finished in %.1f s, %s; undisturbed %.1f s\n", fault.c_str(),
              static_cast<unsigned long long>(ChaosTry()), seconds,
              difference ? "DIFFERENT" : "identical", undisturbed_s);
  std::fflush(stdout);
}

INSTANTIATE_TEST_SUITE_P(
    Faults, ChaosTest,
    ::testing::Values("handshake", "loss5", "loss20", "slow", "partition_feedback", "partition_ppo",
                      "stop_learner", "stop_embedder", "stop_labeler", "stop_actor", "kill_learner",
                      "kill_embedder", "kill_labeler", "kill_actor", "never_deliver"),
    [](const ::testing::TestParamInfo<std::string>& fault) { return fault.param; });

}  // namespace
}  // namespace clrvis
