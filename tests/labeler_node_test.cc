// The labeler node as a real process over real DDS (what it decides is labeler/labeler_loop.h's,
// unit-tested there on a manual clock, DRLHP's comparisons among it): on a round's StateMap it
// answers once with the simulated human's ClusterRanking (clusters ordered by the oracle reward
// of their states); a map it cannot rank stops the process (exit 1); a person's ranking POSTed
// to its page arrives over DDS.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <random>
#include <thread>

#include "core/dds/endpoint.h"
#include "core/dds/feedback_msg.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

// a map of 8 tight groups of 25 states on a circle; group g has oracle reward g (+ noise)
struct Round {
  std::vector<msg::LabelFrame> frames;
  msg::StateMap map;
  std::map<uint64_t, double> reward;
};

Round MakeRound(uint32_t round) {
  Round r;
  std::mt19937_64 rng(round);
  std::normal_distribution<double> n(0.0, 1.0);
  r.map.round(round);
  std::vector<uint64_t> ids;
  std::vector<float> xy;
  for (int g = 0; g < 8; ++g) {
    for (int k = 0; k < 25; ++k) {
      const uint64_t id = round * 100000 + g * 100 + k;
      msg::LabelFrame f;
      f.round(round);
      f.state_id(id);
      f.state(std::vector<float>(11, 0.f));
      f.oracle_reward(g + 0.05 * n(rng));
      r.reward[id] = f.oracle_reward();
      r.frames.push_back(f);
      ids.push_back(id);
      xy.push_back(static_cast<float>(30 * std::cos(g * 0.785) + n(rng)));
      xy.push_back(static_cast<float>(30 * std::sin(g * 0.785) + n(rng)));
    }
  }
  r.map.state_ids(ids);
  r.map.xy(xy);
  return r;
}

class LabelerNodeTest : public ::testing::Test {
 protected:
  void Start(const std::string& labeler_yaml) {
    domain_ = testing::UniqueDomainId() + 12;
    config_ = ::testing::TempDir() + "/labeler_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(config_) << "env: {name: reacher}\ndds: {discovery_deadline_s: 0}\nlabeler:\n"
                           << labeler_yaml;  // the test plays the labeler's peers
    dds::ParticipantOptions o;
    o.domain_id = domain_;
    o.partition = testing::UniquePartition();
    participant_ = std::move(dds::Participant::Create(o)).value();
    frames_ = std::move(dds::Writer<msg::LabelFrame>::Create(participant_.get())).value();
    maps_ = std::move(dds::Writer<msg::StateMap>::Create(participant_.get())).value();
    rankings_ = std::move(dds::Reader<msg::ClusterRanking>::Create(participant_.get())).value();
    comparisons_ = std::move(dds::Reader<msg::Comparisons>::Create(participant_.get())).value();
    auto started = testing::StartProcess({testing::BuiltProgram("deploy/clrvis"), "labeler",
                                          "--config", config_, "--domain", std::to_string(domain_),
                                          "--partition", testing::UniquePartition()});
    ASSERT_TRUE(started.has_value());
    node_.emplace(std::move(*started));
    ASSERT_TRUE(frames_->WaitForReaders(1, 30s).ok());
    ASSERT_TRUE(maps_->WaitForReaders(1, 30s).ok());
  }
  void Publish(const Round& round) {
    for (const auto& f : round.frames) ASSERT_TRUE(frames_->Write(f).ok());
    ASSERT_TRUE(maps_->Write(round.map).ok());
  }
  void Stop() {
    node_->Signal(SIGINT);
    EXPECT_EQ(node_->Wait(20s), std::optional<int>(0));
  }

  int domain_ = 0;
  std::string config_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Writer<msg::StateMap>> maps_;
  std::unique_ptr<dds::Reader<msg::ClusterRanking>> rankings_;
  std::unique_ptr<dds::Reader<msg::Comparisons>> comparisons_;
  std::optional<ChildProcess> node_;
};

TEST_F(LabelerNodeTest, SimulatedHumanRanksTheClustersOfEachMap) {
  Start(
      "  kind: simulated\n"
      "  simulated_human: {num_clusters: 8, ranked_clusters: 4, seconds_per_ranking: 40}\n");
  // a map without positions (what the embedder sends a DRLHP labeler) is not a map to rank
  Round unplaced = MakeRound(2);
  unplaced.map.xy({});
  Publish(unplaced);
  msg::ClusterRanking m;
  EXPECT_FALSE(rankings_->TakeWithin(1500ms, &m).ok());
  const Round round = MakeRound(3);
  Publish(round);
  ASSERT_TRUE(rankings_->TakeWithin(30s, &m).ok());
  const auto ranking = FromMessage(m);
  ASSERT_TRUE(ranking.Validate().ok()) << ranking.Validate().ToString();
  EXPECT_EQ(ranking.round, 3u);
  EXPECT_EQ(ranking.labeler_kind, "simulated");
  EXPECT_DOUBLE_EQ(ranking.human_seconds, 40.0);
  ASSERT_EQ(ranking.clusters.size(), 4u);
  double previous = -1e9;
  for (const auto& cluster : ranking.clusters) {
    double mean = 0;
    for (uint64_t id : cluster) mean += round.reward.at(id) / cluster.size();
    EXPECT_GT(mean, previous);  // lowest reward first
    previous = mean;
  }
  // the same map again is not answered twice
  ASSERT_TRUE(maps_->Write(round.map).ok());
  EXPECT_FALSE(rankings_->TakeWithin(1500ms, &m).ok());
  Stop();
}

// A map the simulated human cannot rank (every cluster below the size filter) stops the
// labeler with an error, so that `clrvis run` stops the run and names the log, rather than
// leaving the learner waiting for the round's feedback for ever.
TEST_F(LabelerNodeTest, AMapThatCannotBeRankedStopsTheLabelerWithAnError) {
  Start(
      "  kind: simulated\n"
      "  simulated_human: {num_clusters: 8, min_cluster_size: 100}\n");
  Publish(MakeRound(1));  // 8 groups of 25 states
  EXPECT_EQ(node_->Wait(60s), std::optional<int>(1));
  msg::ClusterRanking m;
  EXPECT_FALSE(rankings_->TakeWithin(100ms, &m).ok());  // nothing half-made was published
}

// The human kind: the map goes to the web page's API, a ranking POSTed there is fsync'd to the
// log and arrives over DDS as the round's ClusterRanking.
TEST_F(LabelerNodeTest, HumanRankingFromThePageArrivesOverDds) {
  const int port = 20000 + static_cast<int>(getpid() % 20000);
  const std::string log = ::testing::TempDir() + "/human_" + std::to_string(getpid()) + ".jsonl";
  unlink(log.c_str());
  Start("  kind: human\n  human: {port: " + std::to_string(port) +
        ", token: t0ken-of-the-labeler-node-test-0123, log_file: " + log + "}\n");
  Round round = MakeRound(2);
  for (auto& f : round.frames) f.image_png({0x89, 'P', 'N', 'G'});
  Publish(round);
  httplib::Client page("127.0.0.1", port);
  page.set_default_headers({{"Authorization", "token t0ken-of-the-labeler-node-test-0123"},
                            {"X-Requested-With", "clrvis"}});
  std::string map_body;
  for (int k = 0; k < 100 && map_body.empty(); ++k) {
    auto res = page.Get("/api/map");
    if (res && res->status == 200) {
      map_body = res->body;
    } else {
      std::this_thread::sleep_for(100ms);
    }
  }
  ASSERT_FALSE(map_body.empty());
  EXPECT_EQ(map_body.find("reward"), std::string::npos);
  httplib::Client stranger("127.0.0.1", port);
  EXPECT_EQ(stranger.Get("/api/map", {{"Authorization", "token wrong"}})->status, 403);
  const std::string first = std::to_string(round.map.state_ids()[0]);
  EXPECT_EQ(page.Get(("/api/image/" + first).c_str())->body.size(), 4u);
  std::this_thread::sleep_for(300ms);
  const std::string a = std::to_string(round.map.state_ids()[0]);
  const std::string b = std::to_string(round.map.state_ids()[1]);
  const std::string c = std::to_string(round.map.state_ids()[150]);
  auto bad =
      page.Post("/api/ranking", R"({"round": 2, "clusters": [[")" + a + R"("]], "seconds": 0.2})",
                "application/json");
  EXPECT_EQ(bad->status, 422);
  msg::ClusterRanking m;
  EXPECT_FALSE(rankings_->TakeWithin(500ms, &m).ok());  // nothing published for it
  auto good = page.Post("/api/ranking",
                        R"({"round": 2, "clusters": [[")" + a + R"(", ")" + b + R"("], [")" + c +
                            R"("]], "seconds": 0.25})",
                        "application/json");
  ASSERT_EQ(good->status, 200) << good->body;
  ASSERT_TRUE(rankings_->TakeWithin(10s, &m).ok());
  const auto ranking = FromMessage(m);
  ASSERT_TRUE(ranking.Validate().ok());
  EXPECT_EQ(ranking.labeler_kind, "human");
  EXPECT_EQ(ranking.round, 2u);
  ASSERT_EQ(ranking.clusters.size(), 2u);
  EXPECT_EQ(ranking.clusters[1], (std::vector<uint64_t>{round.map.state_ids()[150]}));
  EXPECT_DOUBLE_EQ(ranking.human_seconds, 0.25);
  std::ifstream in(log);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_NE(line.find("\"round\":2"), std::string::npos) << line;
  Stop();
}

}  // namespace
}  // namespace clrvis
