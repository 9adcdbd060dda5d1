// Scale: one short run with N actors (1 to 16), all on one host (`clrvis run`, the reference),
// and with them spread over four test hosts (network namespaces on one bridge,
// tests/support/netns.h) while the learner, embedder and labeler run on a fifth (`clrvis run
// --actors 0`), everything started at the same moment. The spread actors find the run
//   peers_N    by unicast peers, with DDS Security (the cross-host default), or
//   server_N   through a Fast DDS discovery server on the run's host (`--serve-discovery`;
//              without security: Debian's fast-discovery-server has none).
// A spread run computes the one-host run's bytes (deploy/run/run_compare.h: curves, metrics,
// dataset, checkpoints, maps). Each test prints one "scale:" line — placement, actors, the
// seconds the learner took to meet all its actors (its `actors_met_ms`: discovery and
// handshakes), the rollouts' env steps per second (the median PPO update's steps over its
// collection time, curve_wall.csv) and the run's seconds — which bench/scale_bench collects;
// no time is asserted. Label `scale` (minutes each; the spread ones need root).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>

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

// Two rounds of 32 rollouts of 512 steps each (whatever N divides them into), 320 states a
// round: short PPO, the whole loop.
std::string ScaleConfig(int actors) {
  testing::ShortRun run;
  run.interval = 16384;
  run.states = 320;
  run.actors = actors;
  return testing::ShortRunConfig(run);
}

struct Placement {
  std::string how;  // one_host, peers, server
  int actors = 0;
};

Placement ParsePlacement(const std::string& name) {
  const size_t cut = name.rfind('_');
  return {name.substr(0, cut), std::stoi(name.substr(cut + 1))};
}

// What the run folder says of its speed: the learner's seconds until it met its actors, and
// the rollouts' env steps per second (the median update's).
struct Speed {
  double met_s = 0;
  double steps_per_s = 0;
};

Speed SpeedOf(const std::string& run) {
  Speed s;
  const NodeReport learner = testing::StatusFile(run + "/logs/learner.status.json");
  s.met_s = static_cast<double>(testing::CounterOf(learner, "actors_met_ms")) / 1000.0;
  // env steps of each update (curve.csv) over its collection seconds (curve_wall.csv)
  const std::vector<std::string> curve = testing::ReadLines(run + "/curve.csv");
  const std::vector<std::string> wall = testing::ReadLines(run + "/curve_wall.csv");
  std::vector<double> rates;
  int64_t previous = 0;
  for (size_t k = 1; k < curve.size() && k < wall.size(); ++k) {
    std::istringstream c(curve[k]), w(wall[k]);
    std::string update, steps, collect;
    std::getline(c, update, ',');
    std::getline(c, steps, ',');
    std::getline(w, update, ',');
    std::getline(w, collect, ',');
    const int64_t now = std::stoll(steps);
    const double seconds = std::stod(collect);
    if (seconds > 0) rates.push_back(static_cast<double>(now - previous) / seconds);
    previous = now;
  }
  if (!rates.empty()) {
    std::nth_element(rates.begin(), rates.begin() + rates.size() / 2, rates.end());
    s.steps_per_s = rates[rates.size() / 2];
  }
  return s;
}

void Report(const Placement& p, const std::string& run, double seconds, const char* result) {
  const Speed s = SpeedOf(run);
  std::printf("scale: %s %d actors: met them in %.1f s, %.0f env steps/s, run %.1f s, %s\n",
              p.how.c_str(), p.actors, s.met_s, s.steps_per_s, seconds, result);
  std::fflush(stdout);
}

class ScaleTest : public ::testing::TestWithParam<std::string> {
 protected:
  static constexpr const char* kHosts[] = {"a", "b", "c", "d"};

  void TearDown() override {
    actors_.clear();  // kills any still running
    run_.reset();
    net_.reset();
  }

  // the spread run: `clrvis run --actors 0` on host l, N/4 actors on each of hosts a-d
  void RunSpread(const Placement& p, const std::string& dir) {
    const std::string tag = std::to_string(getpid() % 10000);
    std::string error;
    auto net = testing::TestNetwork::Create({"l", "a", "b", "c", "d"}, tag, &error);
    ASSERT_TRUE(net.has_value()) << error;
    net_.emplace(std::move(*net));
    const std::string config = dir + "/config.yaml";
    std::ofstream out(config);
    out << ScaleConfig(p.actors);
    std::string run_side, actor_side;
    const std::string partition = " --domain 9 --partition s" + tag;
    if (p.how == "peers") {
      ASSERT_EQ(Sh(Clrvis() + " security init " + dir + "/keys > " + dir + "/keys.log && " +
                   Clrvis() + " security export " + dir + "/keys --identity actor --out " + dir +
                   "/actor-keys >> " + dir + "/keys.log"),
                0)
          << ReadFile(dir + "/keys.log");
      out << "security: {keystore: keys}\n";
      run_side = " --peers ";
      for (const char* h : kHosts) run_side += net_->Address(h) + (h[0] == 'd' ? "" : ",");
      actor_side = " --peers " + net_->Address("l") + " --keystore " + dir + "/actor-keys";
    } else {
      const std::string server = " --discovery-server " + net_->Address("l") + ":11811 --insecure";
      run_side = server + " --serve-discovery";
      actor_side = server;  // and the run's id, once its folder says it
    }
    out.close();
    const auto start = Clock::now();
    auto run = net_->Start("l",
                           Clrvis() + " run " + config + " --out " + dir + "/run --actors 0" +
                               partition + run_side + " --status-every 5 --no-dashboard",
                           dir + "/launcher.log", /*private_shm=*/false);
    ASSERT_TRUE(run.has_value());
    run_.emplace(std::move(*run));
    if (p.how == "server") {
      // an insecure run's actors name its run id, which its folder records as it starts
      const std::string run_id = testing::RunIdOf(dir + "/run");  // (waits for it)
      ASSERT_FALSE(run_id.empty()) << ReadFile(dir + "/launcher.log");
      actor_side += " --run-id " + run_id;
    }
    for (int k = 0; k < p.actors; ++k) {
      const std::string host = kHosts[k % 4];
      const std::string id = "remote-" + host + "-" + std::to_string(k / 4);
      auto a = net_->Start(host,
                           Clrvis() + " actor --config " + config + partition + actor_side +
                               " --id " + id + " --status-file " + dir + "/" + id + ".status.json",
                           dir + "/" + id + ".log");
      ASSERT_TRUE(a.has_value());
      actors_.push_back(std::move(*a));
    }
    ASSERT_EQ(run_->Wait(900s), std::optional<int>(0)) << ReadFile(dir + "/launcher.log");
    seconds_ = std::chrono::duration<double>(Clock::now() - start).count();
    for (ChildProcess& a : actors_) EXPECT_EQ(a.Wait(60s), std::optional<int>(0));  // by themselves
  }

  std::optional<testing::TestNetwork> net_;
  std::optional<ChildProcess> run_;
  std::vector<ChildProcess> actors_;
  double seconds_ = 0;
};

TEST_P(ScaleTest, TheRunComputesTheOneHostRunsBytes) {
  const Placement p = ParsePlacement(GetParam());
  const testing::ReferenceRun reference =
      testing::CachedRun("scale" + std::to_string(p.actors), ScaleConfig(p.actors));
  ASSERT_TRUE(reference.ok);
  if (p.how == "one_host") {
    Report(p, reference.dir, reference.seconds, "the reference");
    return;
  }
  if (geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  const std::string dir =
      ::testing::TempDir() + "/scale_" + std::to_string(getpid()) + "_" + GetParam();
  Sh("rm -rf " + dir + " && mkdir -p " + dir);
  RunSpread(p, dir);
  if (HasFatalFailure()) return;
  const auto difference = cli::FirstDifference(reference.dir, dir + "/run");
  EXPECT_FALSE(difference.has_value()) << difference->Describe();
  Report(p, dir + "/run", seconds_, difference ? "DIFFERENT" : "identical");
}

INSTANTIATE_TEST_SUITE_P(Placements, ScaleTest,
                         ::testing::Values("one_host_1", "one_host_2", "one_host_4", "one_host_8",
                                           "one_host_16", "peers_4", "peers_8", "peers_16",
                                           "server_4", "server_8", "server_16"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace clrvis
