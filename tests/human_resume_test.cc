// A ranking a person gave is never lost: `clrvis run` with the human labeler on a one-round
// Reacher run; this test plays the person over the labeling page's HTTP API, with the learner
// stopped (SIGSTOP) between the page's submit and its fit, and killed (SIGKILL) before it could
// read the ranking from DDS. The person got a 200, so the ranking is in the labeler's log (with
// the states it ranks) and not in the learner's dataset; the run stops, and `clrvis run
// --resume` takes it from the log: the dataset holds exactly the person's ranking, of exactly
// the states the page showed, and the round's metrics charge the person's seconds. The page's
// token is read where the person reads it, the launcher's output, and is in no file of the run.
#include <dirent.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/ranking_log.h"
#include "learner/comparison_dataset.h"
#include "tests/support/processes.h"

// after Eigen (learner/comparison_dataset.h): it brings <resolv.h>, whose _res macro would
// rename a parameter of Eigen's
#include <httplib.h>

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::FindProcesses;
using testing::ReadFile;

// every regular file under `dir`
std::vector<std::string> FilesUnder(const std::string& dir) {
  std::vector<std::string> files;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string name = e->d_name, path = dir + "/" + name;
      if (name == "." || name == "..") continue;
      if (e->d_type == DT_DIR) {
        for (std::string& f : FilesUnder(path)) files.push_back(std::move(f));
      } else if (e->d_type == DT_REG) {
        files.push_back(path);
      }
    }
    closedir(d);
  }
  return files;
}

class HumanResumeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = ::testing::TempDir() + "/human_resume_" + std::to_string(getpid());
    run_dir_ = base_ + "/run";
    std::system(("rm -rf " + base_ + " && mkdir -p " + base_).c_str());
    testing::ShortRun run;
    run.rounds = 1;
    run.states = 200;
    run.labeler = "{kind: human, human: {port: " + std::to_string(port_) + "}}";
    run.domain = testing::UniqueDomainId() + 32;
    std::ofstream(base_ + "/run.yaml") << testing::ShortRunConfig(run);
  }
  ChildProcess Launch(const std::string& args) {
    return testing::StartRun(args, base_ + "/launcher.log");
  }
  std::string launcher_log() { return ReadFile(base_ + "/launcher.log"); }
  // the page's token, from the launcher's output (the person's terminal); "" until it is there
  // (the labeling page's line: the dashboard's link has another port and token)
  std::string TokenShown() {
    const std::string said = launcher_log(), key = ":" + std::to_string(port_) + "/?token=";
    const size_t at = said.find(key);
    if (at == std::string::npos || said.size() < at + key.size() + 64) return "";
    return said.substr(at + key.size(), 64);
  }

  std::string base_, run_dir_;
  const int port_ = 20000 + static_cast<int>((getpid() + 4099) % 20000);
};

TEST_F(HumanResumeTest, ARankingTheLearnerNeverGotIsTakenFromTheLogOnResume) {
  auto run = Launch(base_ + "/run.yaml --out " + run_dir_);
  // the person opens the page with the address the launcher shows: round 0's map, once the
  // actors' states are embedded
  std::string token;
  const auto deadline = std::chrono::steady_clock::now() + 240s;
  while ((token = TokenShown()).empty() && std::chrono::steady_clock::now() < deadline) {
    ASSERT_FALSE(run.Wait(200ms).has_value()) << launcher_log();
  }
  ASSERT_EQ(token.size(), 64u) << launcher_log();
  httplib::Client page("127.0.0.1", port_);
  page.set_connection_timeout(2);
  page.set_default_headers({{"Authorization", "token " + token}, {"X-Requested-With", "clrvis"}});
  nlohmann::json map;
  while (std::chrono::steady_clock::now() < deadline) {
    auto res = page.Get("/api/map");
    if (res && res->status == 200) {
      map = nlohmann::json::parse(res->body);
      break;
    }
    ASSERT_FALSE(run.Wait(200ms).has_value()) << launcher_log();
  }
  ASSERT_FALSE(map.is_null()) << "the page never showed a map\n" << launcher_log();
  ASSERT_EQ(map["round"], 0);
  const std::vector<std::string> ids = map["ids"].get<std::vector<std::string>>();
  ASSERT_GE(ids.size(), 4u);
  // two clusters: the first half of the map's states below the second
  const size_t half = ids.size() / 2;
  const std::vector<std::string> low(ids.begin(), ids.begin() + half),
      high(ids.begin() + half, ids.end());
  std::this_thread::sleep_for(1500ms);  // the person's time on the page

  const auto learner = FindProcesses({run_dir_, " learner "});
  ASSERT_EQ(learner.size(), 1u);
  ASSERT_EQ(kill(learner[0], SIGSTOP), 0);
  const std::string body =
      nlohmann::json{{"round", 0}, {"clusters", {low, high}}, {"seconds", 1.5}}.dump();
  auto submitted = page.Post("/api/ranking", body, "application/json");
  ASSERT_TRUE(submitted);
  ASSERT_EQ(submitted->status, 200) << submitted->body;  // the person is told it was received
  ASSERT_EQ(kill(learner[0], SIGKILL), 0);
  EXPECT_EQ(run.Wait(60s), std::optional<int>(1)) << launcher_log();
  EXPECT_TRUE(FindProcesses({run_dir_}).empty());
  // the token was on the terminal only: in no file of the run (its logs, its config copy)
  std::string holding;
  for (const std::string& file : FilesUnder(run_dir_)) {
    if (ReadFile(file).find(token) != std::string::npos) holding += " " + file;
  }
  EXPECT_TRUE(holding.empty()) << "the page's token is in" << holding;
  {
    // the learner never stored it: the log is all there is
    auto dataset = ComparisonDataset::Open(run_dir_ + "/comparisons.log", 11);
    ASSERT_TRUE(dataset.ok()) << dataset.status().ToString();
    EXPECT_TRUE((*dataset)->rankings().empty());
  }
  auto logged = LoggedRankingsOf(run_dir_ + "/human_rankings.jsonl", 0);
  ASSERT_TRUE(logged.ok()) << logged.status().ToString();
  ASSERT_EQ(logged->size(), 1u);
  const HumanRanking person = (*logged)[0];
  EXPECT_EQ(person.states.size(), ids.size());

  auto resumed = Launch("--resume " + run_dir_);
  ASSERT_EQ(resumed.Wait(300s), std::optional<int>(0)) << launcher_log();
  auto dataset = ComparisonDataset::Open(run_dir_ + "/comparisons.log", 11);
  ASSERT_TRUE(dataset.ok()) << dataset.status().ToString();
  ASSERT_EQ((*dataset)->rankings().size(), 1u);
  const ClusterRanking& stored = (*dataset)->rankings()[0];
  EXPECT_EQ(stored.labeler_kind, "human");
  EXPECT_EQ(stored.human_seconds, 1.5);
  ASSERT_EQ(stored.clusters.size(), 2u);
  for (size_t c = 0; c < 2; ++c) {
    const std::vector<std::string>& want = c == 0 ? low : high;
    ASSERT_EQ(stored.clusters[c].size(), want.size());
    for (size_t k = 0; k < want.size(); ++k) {
      EXPECT_EQ(std::to_string(stored.clusters[c][k]), want[k]);
    }
  }
  for (const auto& [id, state] : person.states) {
    ASSERT_TRUE((*dataset)->HasState(id)) << id;
    for (size_t i = 0; i < state.size(); ++i) {
      EXPECT_EQ((*dataset)->State(id)[i], static_cast<double>(state[i])) << id << " " << i;
    }
  }
  const auto metrics = testing::ReadLines(run_dir_ + "/metrics.csv");
  ASSERT_EQ(metrics.size(), 2u) << ReadFile(run_dir_ + "/metrics.csv");
  EXPECT_EQ(metrics[1].rfind("0,1.500,10240,", 0), 0u) << metrics[1];
}

}  // namespace
}  // namespace clrvis
