// `clrvis status` on a live run, as a user watches one: every node of the run (learner,
// embedder, labeler, actor) appears with its host, health, round and the counters that say
// what it is doing, found through RUN/session.json; without the folder, the domain's every
// partition ('*') shows them too; a folder that is not a run's is a clear error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/host_name.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;

// `clrvis status ARGS --once --json`'s nodes by role (the last of a role), or an empty map
std::map<std::string, nlohmann::json> StatusOnce(const std::string& args, const std::string& out) {
  auto p = testing::StartProcess({"/bin/sh", "-c",
                                  testing::BuiltProgram("deploy/clrvis") + " status " + args +
                                      " --once --json --wait 1.5 > " + out + " 2>&1"});
  EXPECT_TRUE(p.has_value());
  if (!p || p->Wait(60s) != std::optional<int>(0)) return {};
  const nlohmann::json nodes = nlohmann::json::parse(ReadFile(out), nullptr, false);
  std::map<std::string, nlohmann::json> by_role;
  if (!nodes.is_array()) return by_role;
  for (const auto& n : nodes) by_role[n.value("role", "")] = n;
  return by_role;
}

TEST(StatusTest, ShowsEveryNodeOfALiveRun) {
  const std::string base = ::testing::TempDir() + "/status_" + std::to_string(getpid());
  std::system(("rm -rf " + base + " && mkdir -p " + base).c_str());
  testing::ShortRun config;
  config.rounds = 200;  // longer than the test looks: it stops the run once it has seen it all
  config.domain = testing::UniqueDomainId();
  std::ofstream(base + "/run.yaml") << testing::ShortRunConfig(config);
  const std::string run_dir = base + "/run";
  ChildProcess run = testing::StartRun(base + "/run.yaml --out " + run_dir, base + "/launcher.log");

  const std::string host = HostName();
  std::map<std::string, nlohmann::json> seen;  // the first status of each role with a host
  std::map<std::string, nlohmann::json> everywhere;
  const auto deadline = std::chrono::steady_clock::now() + 300s;
  while (std::chrono::steady_clock::now() < deadline && !run.Poll()) {
    for (const auto& [role, node] : StatusOnce(run_dir, base + "/status.json")) {
      if (!node.value("host", "").empty() && !seen.count(role)) seen[role] = node;
    }
    // (a participant that is not loopback-only finds the run's loopback-only ones when they
    // announce themselves, every few seconds: asked again until the learner is among them)
    if (seen.size() >= 4 && !everywhere.count("learner")) {
      everywhere = StatusOnce("--domain " + std::to_string(config.domain), base + "/any.json");
    }
    if (seen.size() >= 4 && everywhere.count("learner")) break;
    std::this_thread::sleep_for(200ms);
  }
  for (const char* role : {"learner", "embedder", "labeler", "actor"}) {
    ASSERT_TRUE(seen.count(role)) << role << "\n" << ReadFile(base + "/status.json");
    const nlohmann::json& n = seen[role];
    EXPECT_EQ(n["host"], host) << n;
    EXPECT_TRUE(n["age_s"].get<double>() < 10) << n;
    EXPECT_NE(std::string("degraded"), n["health"].get<std::string>()) << n;
  }
  // what each says it is doing
  EXPECT_TRUE(seen["learner"]["counters"].contains("env_steps")) << seen["learner"];
  for (const char* c : {"round_frames", "round_frames_wanted", "train_step", "maps", "frames"}) {
    EXPECT_TRUE(seen["embedder"]["counters"].contains(c)) << c << " " << seen["embedder"];
  }
  EXPECT_FALSE(seen["embedder"]["detail"].get<std::string>().empty()) << seen["embedder"];
  EXPECT_TRUE(seen["labeler"]["counters"].contains("maps_answered")) << seen["labeler"];
  EXPECT_FALSE(seen["labeler"]["detail"].get<std::string>().empty()) << seen["labeler"];
  EXPECT_EQ(seen["actor"]["node_id"], "actor-0");
  // the domain's every partition shows the run's learner too
  EXPECT_TRUE(everywhere.count("learner")) << ReadFile(base + "/any.json");

  // stopped by the test: the launcher stops every node and says how to resume
  ASSERT_FALSE(run.Poll()) << ReadFile(base + "/launcher.log");
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(300s), std::optional<int>(130)) << ReadFile(base + "/launcher.log");
  // the run's folder names the way to watch it
  EXPECT_NE(ReadFile(base + "/launcher.log").find("clrvis status " + run_dir), std::string::npos);

  // watching a run it no longer hears (as a stalled DDS Security handshake would hide its
  // nodes): a new participant after dds.discovery_deadline_s, and it goes on watching
  std::string yaml = testing::ShortRunConfig(config);
  const std::string dds = "dds: {domain_id: " + std::to_string(config.domain) + "}";
  ASSERT_NE(yaml.find(dds), std::string::npos) << yaml;
  yaml.replace(yaml.find(dds), dds.size(),
               "dds: {domain_id: " + std::to_string(config.domain) + ", discovery_deadline_s: 1}");
  std::ofstream(base + "/watch.yaml") << yaml;
  auto watch = testing::StartProcess(
      {"/bin/sh", "-c",
       "exec " + testing::BuiltProgram("deploy/clrvis") + " status " + run_dir + " --config " +
           base + "/watch.yaml --json --every 0.5 > " + base + "/watch.txt 2>&1"});
  ASSERT_TRUE(watch.has_value());
  EXPECT_TRUE(testing::WaitForLog(base + "/watch.txt", "a new participant"))
      << ReadFile(base + "/watch.txt");
  watch->Signal(SIGINT);
  EXPECT_EQ(watch->Wait(30s), std::optional<int>(0)) << ReadFile(base + "/watch.txt");
  EXPECT_NE(ReadFile(base + "/watch.txt").find("no status of the run's learner, embedder, labeler"),
            std::string::npos)
      << ReadFile(base + "/watch.txt");

  // not a run's folder: exit 2, naming the file
  auto p = testing::StartProcess({"/bin/sh", "-c",
                                  testing::BuiltProgram("deploy/clrvis") + " status " + base +
                                      " --once > " + base + "/bad.txt 2>&1"});
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->Wait(60s), std::optional<int>(2));
  EXPECT_NE(ReadFile(base + "/bad.txt").find(base + "/session.json"), std::string::npos)
      << ReadFile(base + "/bad.txt");
  std::system(("rm -rf " + base).c_str());
}

}  // namespace
}  // namespace clrvis
