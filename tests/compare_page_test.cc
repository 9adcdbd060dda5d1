// The comparison page (DRLHP with a person) in a real browser against its real server: real
// Reacher renders of five pairs, labeler/web/test/compare_driver.mjs (Debian's Chromium) answers
// them left (by the keyboard), right, equal, skip, left; a second tab's answer to the pair the
// first answered is refused. Every answer reaches the sink once, in order, is logged durably
// with both states' observations, and the round's comparisons are made of the log (skip left
// out; every answer's seconds counted). The screenshot is kept in the build tree
// (tests/artifacts/compare_page.png). And the same through the labeler node over DDS: a DRLHP
// round's map of states, the person's answers, the round's Comparisons out.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "actors/env.h"
#include "actors/renderer.h"
#include "core/comparison_log.h"
#include "core/dds/endpoint.h"
#include "core/dds/feedback_msg.h"
#include "core/files.h"
#include "core/image.h"
#include "labeler/compare_server.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

constexpr uint32_t kRound = 3;

// ten Reacher states (the arm at ten shoulder angles), their frames and observations
std::unordered_map<uint64_t, ComparedState> States() {
  std::unordered_map<uint64_t, ComparedState> states;
  auto env = std::move(Env::Create("reacher")).value();
  auto renderer = std::move(Renderer::Create(env->model(), 64, 64, "label")).value();
  for (int k = 0; k < 10; ++k) {
    const double qpos[4] = {0.6 * k, 0.3, -0.1, -0.1};
    const double qvel[4] = {0, 0, 0, 0};
    EXPECT_TRUE(env->SetState(qpos, qvel).ok());
    Image image;
    EXPECT_TRUE(renderer->Render(env->data(), &image).ok());
    std::vector<float> state(11, 0.f);
    state[0] = 0.6f * static_cast<float>(k);
    state[1] = 1e-7f * static_cast<float>(k + 1);
    states[(uint64_t{1} << 60) + static_cast<uint64_t>(k)] = {*EncodePng(image), state};
  }
  return states;
}

TEST(ComparePageTest, APersonComparesPairsInARealBrowser) {
  ASSERT_EQ(access("/usr/bin/chromium", X_OK), 0)
      << "Debian's chromium is needed (deploy/install-deps.sh installs it)";
  const std::string dir = std::string(CLRVIS_BINARY_DIR) + "/tests/artifacts";
  ASSERT_TRUE(MakeDirectories(dir).ok());
  const std::string tag = std::to_string(getpid());
  const std::string log_path = ::testing::TempDir() + "/compare_" + tag + ".jsonl";
  const std::string result_file = ::testing::TempDir() + "/compare_result_" + tag + ".json";
  unlink(log_path.c_str());
  auto log = std::move(ComparisonLogWriter::Open(log_path, "reacher")).value();
  std::mutex mutex;
  std::vector<PairAnswer> answers;
  auto server = HumanCompareServer::Start({}, [&](const PairAnswer& a) {
    CLRVIS_RETURN_IF_ERROR(log->Append("human-0", a));  // durable first, as the node does
    std::lock_guard<std::mutex> lock(mutex);
    answers.push_back(a);
    return Status::Ok();
  });
  ASSERT_TRUE(server.ok()) << server.status().ToString();
  const uint64_t base = uint64_t{1} << 60;  // beyond 2^53: ids travel as strings
  const std::vector<std::pair<uint64_t, uint64_t>> pairs = {{base + 0, base + 5},
                                                            {base + 1, base + 2},
                                                            {base + 3, base + 9},
                                                            {base + 4, base + 8},
                                                            {base + 6, base + 7}};
  const auto states = States();
  (*server)->SetPairs(kRound, pairs, states, {});

  const std::vector<std::string> choices = {"left", "right", "equal", "skip", "left"};
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ",") + c;
  const auto started = std::chrono::steady_clock::now();
  auto driver = testing::StartProcess(
      {CLRVIS_NODE, std::string(CLRVIS_SOURCE_DIR) + "/labeler/web/test/compare_driver.mjs",
       "--url",
       "http://127.0.0.1:" + std::to_string((*server)->port()) + "/?token=" + (*server)->token(),
       "--choices", list, "--screenshot", dir + "/compare_page.png", "--out", result_file});
  ASSERT_TRUE(driver.has_value());
  ASSERT_EQ(driver->Wait(120s), std::optional<int>(0)) << "the compare driver failed (its stderr)";
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(answers.size(), choices.size());  // the second tab's answer never reached it
  double seconds = 0;
  for (size_t k = 0; k < choices.size(); ++k) {
    EXPECT_EQ(answers[k].index, static_cast<int>(k));
    EXPECT_EQ(answers[k].first, pairs[k].first);
    EXPECT_EQ(answers[k].second, pairs[k].second);
    EXPECT_STREQ(PairChoiceName(answers[k].choice), choices[k].c_str());
    EXPECT_GT(answers[k].seconds, 0);
    seconds += answers[k].seconds;
  }
  EXPECT_LT(seconds, wall);
  const nlohmann::json result = nlohmann::json::parse(std::ifstream(result_file));
  EXPECT_NE(result["refusal"].get<std::string>().find("already answered"), std::string::npos)
      << result.dump();
  const auto c = (*server)->counters();
  EXPECT_EQ(c.accepted, choices.size());
  EXPECT_EQ(c.rejected, 1u);
  // logged with both states' observations; the round's comparisons made of the log
  const auto logged = LoggedAnswersOf(log_path, kRound);
  ASSERT_TRUE(logged.ok()) << logged.status().ToString();
  ASSERT_EQ(logged->size(), choices.size());
  for (size_t k = 0; k < choices.size(); ++k) {
    EXPECT_EQ((*logged)[k].choice, answers[k].choice);
    EXPECT_EQ((*logged)[k].states.at(pairs[k].first), states.at(pairs[k].first).state);
  }
  const ComparisonSet set = ComparisonsOf(kRound, "human-0", *logged);
  ASSERT_EQ(set.pairs.size(), 4u);  // the skipped pair left out
  EXPECT_EQ(set.pairs[0].preference, 1.f);
  EXPECT_EQ(set.pairs[1].preference, 0.f);
  EXPECT_EQ(set.pairs[2].preference, 0.5f);
  EXPECT_EQ(set.pairs[3].first, pairs[4].first);
  EXPECT_NEAR(set.human_seconds, seconds, 1e-9);
  EXPECT_TRUE(set.Validate().ok()) << set.Validate().ToString();
}

// DRLHP with a person through the labeler node: a round's frames and its map of states alone
// over DDS to `clrvis labeler` (labeler.kind: human, task: compare); the person answers the 5
// pairs of its equal-time budget on the page; the round's Comparisons arrive over DDS, made of
// the answers, which were logged first.
TEST(ComparePageTest, APersonComparesForADrlhpRunThroughTheLabelerNode) {
  ASSERT_EQ(access("/usr/bin/chromium", X_OK), 0) << "Debian's chromium is needed";
  const std::string tag = std::to_string(getpid());
  const std::string config = ::testing::TempDir() + "/compare_node_" + tag + ".yaml";
  const std::string log = ::testing::TempDir() + "/compare_node_" + tag + ".jsonl";
  const std::string result_file = ::testing::TempDir() + "/compare_node_result_" + tag + ".json";
  unlink(log.c_str());
  const int port = 20000 + static_cast<int>((getpid() + 4271) % 20000);
  const std::string token = "t0ken-of-the-compare-node-test-0123456789";
  std::ofstream(config) << "env: {name: reacher}\nlabeler:\n  kind: human\n  human: {task: "
                           "compare, port: "
                        << port << ", token: " << token << ", log_file: " << log
                        << "}\n  drlhp: {clrvis_seconds_per_round: 15}\n";
  const int domain = testing::UniqueDomainId() + 15;
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.partition = testing::UniquePartition();
  auto participant = std::move(dds::Participant::Create(o)).value();
  auto frames = std::move(dds::Writer<msg::LabelFrame>::Create(participant.get())).value();
  auto maps = std::move(dds::Writer<msg::StateMap>::Create(participant.get())).value();
  auto comparisons = std::move(dds::Reader<msg::Comparisons>::Create(participant.get())).value();
  auto node = testing::StartProcess({testing::BuiltProgram("deploy/clrvis"), "labeler", "--config",
                                     config, "--domain", std::to_string(domain), "--partition",
                                     testing::UniquePartition()});
  ASSERT_TRUE(node.has_value());
  ASSERT_TRUE(frames->WaitForReaders(1, 30s).ok());
  ASSERT_TRUE(maps->WaitForReaders(1, 30s).ok());
  msg::StateMap map;
  map.round(kRound);
  std::vector<uint64_t> ids;
  for (const auto& [id, state] : States()) {
    msg::LabelFrame f;
    f.round(kRound);
    f.state_id(id);
    f.state(state.state);
    f.oracle_reward(0.f);
    f.image_png(state.png);
    ASSERT_TRUE(frames->Write(f).ok());
    ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  map.state_ids(ids);  // no positions: DRLHP's pairs need none
  ASSERT_TRUE(frames->WaitForAcknowledgments(10s).ok());
  ASSERT_TRUE(maps->Write(map).ok());
  auto driver = testing::StartProcess(
      {CLRVIS_NODE, std::string(CLRVIS_SOURCE_DIR) + "/labeler/web/test/compare_driver.mjs",
       "--url", "http://127.0.0.1:" + std::to_string(port) + "/?token=" + token, "--choices",
       "left,right,equal,left,right", "--screenshot",
       ::testing::TempDir() + "/compare_node_" + tag + ".png", "--out", result_file});
  ASSERT_TRUE(driver.has_value());
  ASSERT_EQ(driver->Wait(120s), std::optional<int>(0)) << "the compare driver failed (its stderr)";
  msg::Comparisons m;
  ASSERT_TRUE(comparisons->TakeWithin(10s, &m).ok());
  const ComparisonSet set = FromMessage(m);
  ASSERT_TRUE(set.Validate().ok()) << set.Validate().ToString();
  EXPECT_EQ(set.round, kRound);
  ASSERT_EQ(set.pairs.size(), 5u);
  const std::vector<float> preference = {1.f, 0.f, 0.5f, 1.f, 0.f};
  const nlohmann::json result = nlohmann::json::parse(std::ifstream(result_file));
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(set.pairs[k].preference, preference[k]) << k;
    EXPECT_EQ(std::to_string(set.pairs[k].first), result["answers"][k]["first"]) << k;
  }
  EXPECT_GT(set.human_seconds, 0);
  const auto logged = LoggedAnswersOf(log, kRound);
  ASSERT_TRUE(logged.ok()) << logged.status().ToString();
  EXPECT_EQ(logged->size(), 5u);  // every answer logged before the set went out
  node->Signal(SIGINT);
  EXPECT_EQ(node->Wait(20s), std::optional<int>(0));
}

}  // namespace
}  // namespace clrvis
