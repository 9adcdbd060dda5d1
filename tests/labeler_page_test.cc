// The labeling page in a real browser against a real labeler node: this test publishes a
// round (real Reacher renders, six groups of states on the map) over DDS to `clrvis labeler`
// in human mode, runs labeler/web/test/page_driver.mjs (Debian's Chromium via playwright-core:
// hover, lasso, remove + undo, typed order, drag, submit) and checks that the ClusterRanking
// arriving over DDS is exactly what the page showed, with the page's measured seconds, and that
// it was logged first with the observations of the states it ranks. The
// screenshot before submitting is kept in the build tree (tests/artifacts/labeler_page.png).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>

#include "actors/env.h"
#include "actors/renderer.h"
#include "core/dds/endpoint.h"
#include "core/dds/feedback_msg.h"
#include "core/files.h"
#include "core/image.h"
#include "core/ranking_log.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

constexpr int kGroups = 6;
constexpr int kPerGroup = 20;
constexpr uint32_t kRound = 5;

struct Round {
  std::vector<msg::LabelFrame> frames;
  msg::StateMap map;
  std::vector<std::vector<std::string>> groups;  // ids as the page sees them
};

// Group g: the arm at shoulder angle g * 60 degrees (a little noise per state), drawn on the
// map as a tight blob at angle g * 60 degrees on a circle.
Round MakeRound() {
  Round r;
  auto env = std::move(Env::Create("reacher")).value();
  auto renderer = std::move(Renderer::Create(env->model(), 64, 64, "label")).value();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<uint64_t> ids;
  std::vector<float> xy;
  for (int g = 0; g < kGroups; ++g) {
    r.groups.emplace_back();
    for (int k = 0; k < kPerGroup; ++k) {
      const uint64_t id = (uint64_t{1} << 60) + g * 1000 + k;  // beyond 2^53: ids are strings
      const double angle = g * M_PI / 3;
      const double qpos[4] = {angle + 0.05 * n(rng), 0.5 + 0.05 * n(rng), -0.1, -0.1};
      const double qvel[4] = {0, 0, 0, 0};
      EXPECT_TRUE(env->SetState(qpos, qvel).ok());
      Image image;
      EXPECT_TRUE(renderer->Render(env->data(), &image).ok());
      msg::LabelFrame f;
      f.round(kRound);
      f.state_id(id);
      std::vector<float> state(11, 0.f);  // what the labeler logs with a ranking of it
      state[0] = static_cast<float>(angle);
      state[1] = 0.01f * k + 1e-7f;
      f.state(state);
      f.oracle_reward(static_cast<float>(g));
      f.image_png(*EncodePng(image));
      r.frames.push_back(f);
      ids.push_back(id);
      xy.push_back(static_cast<float>(40 * std::cos(angle) + n(rng)));
      xy.push_back(static_cast<float>(40 * std::sin(angle) + n(rng)));
      r.groups.back().push_back(std::to_string(id));
    }
  }
  r.map.round(kRound);
  r.map.state_ids(ids);
  r.map.xy(xy);
  return r;
}

TEST(LabelerPageTest, APersonRanksClustersInARealBrowser) {
  ASSERT_EQ(access("/usr/bin/chromium", X_OK), 0)
      << "Debian's chromium is needed (deploy/install-deps.sh installs it)";
  const std::string dir = std::string(CLRVIS_BINARY_DIR) + "/tests/artifacts";
  ASSERT_TRUE(MakeDirectories(dir).ok());
  const std::string tag = std::to_string(getpid());
  const std::string config = ::testing::TempDir() + "/page_" + tag + ".yaml";
  const std::string log = ::testing::TempDir() + "/page_" + tag + ".jsonl";
  const std::string groups_file = ::testing::TempDir() + "/page_groups_" + tag + ".json";
  const std::string result_file = ::testing::TempDir() + "/page_result_" + tag + ".json";
  unlink(log.c_str());
  unlink(result_file.c_str());
  const int port = 20000 + static_cast<int>((getpid() + 7919) % 20000);
  std::ofstream(config) << "env: {name: reacher}\nlabeler:\n  kind: human\n  human: {port: " << port
                        << ", token: s3cret-of-the-labeler-page-test-456789, log_file: " << log
                        << "}\n";

  const int domain = testing::UniqueDomainId() + 14;
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.partition = testing::UniquePartition();
  auto participant = std::move(dds::Participant::Create(o)).value();
  auto frames = std::move(dds::Writer<msg::LabelFrame>::Create(participant.get())).value();
  auto maps = std::move(dds::Writer<msg::StateMap>::Create(participant.get())).value();
  auto rankings = std::move(dds::Reader<msg::ClusterRanking>::Create(participant.get())).value();
  auto node = testing::StartProcess({testing::BuiltProgram("deploy/clrvis"), "labeler", "--config",
                                     config, "--domain", std::to_string(domain), "--partition",
                                     testing::UniquePartition()});
  ASSERT_TRUE(node.has_value());
  ASSERT_TRUE(frames->WaitForReaders(1, 30s).ok());
  ASSERT_TRUE(maps->WaitForReaders(1, 30s).ok());

  const Round round = MakeRound();
  for (const auto& f : round.frames) ASSERT_TRUE(frames->Write(f).ok());
  ASSERT_TRUE(frames->WaitForAcknowledgments(10s).ok());
  ASSERT_TRUE(maps->Write(round.map).ok());
  // the page's driver lassos groups 1, 3 and 4 (0-based) as its clusters 1, 2, 3
  const std::vector<int> picked = {1, 3, 4};
  nlohmann::json groups = nlohmann::json::array();
  for (int g : picked) groups.push_back(round.groups[g]);
  std::ofstream(groups_file) << nlohmann::json{{"groups", groups}}.dump();

  const auto started = std::chrono::steady_clock::now();
  auto driver = testing::StartProcess(
      {CLRVIS_NODE, std::string(CLRVIS_SOURCE_DIR) + "/labeler/web/test/page_driver.mjs", "--url",
       "http://127.0.0.1:" + std::to_string(port) +
           "/?token=s3cret-of-the-labeler-page-test-456789",
       "--groups", groups_file, "--screenshot", dir + "/labeler_page.png", "--out", result_file});
  ASSERT_TRUE(driver.has_value());
  ASSERT_EQ(driver->Wait(120s), std::optional<int>(0)) << "the page driver failed (its stderr)";
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  msg::ClusterRanking m;
  ASSERT_TRUE(rankings->TakeWithin(10s, &m).ok());
  const auto ranking = FromMessage(m);
  ASSERT_TRUE(ranking.Validate().ok()) << ranking.Validate().ToString();
  EXPECT_EQ(ranking.round, kRound);
  EXPECT_EQ(ranking.labeler_kind, "human");
  EXPECT_GT(ranking.human_seconds, 0.0);
  EXPECT_LT(ranking.human_seconds, wall);

  // the page's final order, highest reward first, is clusters 2 3 1 = groups 3, 4, 1: the
  // ranking stores lowest first
  const nlohmann::json result = nlohmann::json::parse(std::ifstream(result_file));
  ASSERT_EQ(ranking.clusters.size(), 3u);
  ASSERT_EQ(result["clusters"].size(), 3u);
  const std::vector<int> lowest_first = {1, 4, 3};
  for (size_t c = 0; c < 3; ++c) {
    std::set<std::string> got,
        want(round.groups[lowest_first[c]].begin(), round.groups[lowest_first[c]].end());
    for (uint64_t id : ranking.clusters[c]) got.insert(std::to_string(id));
    EXPECT_EQ(got, want) << "cluster " << c << " (lowest reward first)";
    std::set<std::string> shown(result["clusters"][c].begin(), result["clusters"][c].end());
    EXPECT_EQ(shown, want) << "what the page showed as cluster " << c;
  }
  // logged before it was published, with the observation of every state it ranks
  const auto logged = LoggedRankingsOf(log, kRound);
  ASSERT_TRUE(logged.ok()) << logged.status().ToString();
  ASSERT_EQ(logged->size(), 1u) << "the ranking was not logged before publishing";
  EXPECT_EQ((*logged)[0].ranking.clusters, ranking.clusters);
  std::map<uint64_t, std::vector<float>> sent;
  for (const auto& f : round.frames) sent[f.state_id()] = f.state();
  size_t ranked = 0;
  for (const auto& cluster : ranking.clusters) {
    for (uint64_t id : cluster) {
      ++ranked;
      ASSERT_EQ((*logged)[0].states.count(id), 1u) << id;
      EXPECT_EQ((*logged)[0].states.at(id), sent.at(id)) << id;
    }
  }
  EXPECT_EQ((*logged)[0].states.size(), ranked);

  node->Signal(SIGINT);
  EXPECT_EQ(node->Wait(20s), std::optional<int>(0));
}

}  // namespace
}  // namespace clrvis
