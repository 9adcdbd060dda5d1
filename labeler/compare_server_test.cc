// The comparison page's server (DRLHP with a person): the pairs and frames only with the token,
// never an observation or reward; every kind of bad answer refused with a 4xx and a reason while
// nothing reaches the sink; a good answer taken once, with both states' observations (a second
// tab's answer to the same pair refused); pairs answered before a restart marked answered.
#include "labeler/compare_server.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <nlohmann/json.hpp>

namespace clrvis {
namespace {

class CompareServerTest : public ::testing::Test {
 protected:
  void SetUp() override { Start({}); }
  void Start(std::set<int> answered) {
    server_.reset();
    auto server = HumanCompareServer::Start({}, [this](const PairAnswer& a) {
      answers_.push_back(a);
      return Status::Ok();
    });
    ASSERT_TRUE(server.ok()) << server.status().ToString();
    server_ = std::move(server).value();
    std::unordered_map<uint64_t, ComparedState> states;
    for (uint64_t id = 100; id < 110; ++id) {
      states[id] = {{0x89, 'P', 'N', 'G', static_cast<uint8_t>(id)},
                    {0.5f * static_cast<float>(id), 1e-3f}};
    }
    server_->SetPairs(4, {{100, 101}, {102, 103}, {104, 105}}, std::move(states),
                      std::move(answered));
    stranger_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    page_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    page_->set_default_headers(
        {{"Authorization", "token " + server_->token()}, {"X-Requested-With", "clrvis"}});
  }
  int Post(const std::string& body, std::string* reason = nullptr) {
    auto res = page_->Post("/api/comparison", body, "application/json");
    if (!res) return -1;
    if (reason != nullptr) *reason = res->body;
    return res->status;
  }
  std::string Answer(int index, const char* choice, double seconds = 0.01, int round = 4) {
    return nlohmann::json{
        {"round", round}, {"index", index}, {"choice", choice}, {"seconds", seconds}}
        .dump();
  }

  std::vector<PairAnswer> answers_;
  std::unique_ptr<HumanCompareServer> server_;
  std::unique_ptr<httplib::Client> stranger_, page_;
};

TEST_F(CompareServerTest, ServesThePairsAndFramesOnlyWithTheToken) {
  EXPECT_EQ(stranger_->Get("/api/pairs")->status, 403);
  EXPECT_EQ(stranger_->Get("/api/image/100")->status, 403);
  EXPECT_EQ(nlohmann::json::parse(page_->Get("/api/task")->body)["task"], "compare");
  auto res = page_->Get("/api/pairs");
  ASSERT_EQ(res->status, 200);
  const auto j = nlohmann::json::parse(res->body);
  EXPECT_EQ(j["round"], 4);
  ASSERT_EQ(j["pairs"].size(), 3u);
  EXPECT_EQ(j["pairs"][1]["first"], "102");
  EXPECT_EQ(j["pairs"][1]["second"], "103");
  EXPECT_EQ(j["pairs"][1]["answered"], false);
  EXPECT_EQ(res->body.find("0.001"), std::string::npos);  // never the observations
  auto image = page_->Get("/api/image/103");
  ASSERT_EQ(image->status, 200);
  EXPECT_EQ(image->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(static_cast<uint8_t>(image->body[4]), 103);
  EXPECT_EQ(page_->Get("/api/image/999")->status, 404);
  EXPECT_EQ(page_->Get("/api/image/99999999999999999999")->status, 404);
}

TEST_F(CompareServerTest, BadAnswersAreRefusedAndChangeNothing) {
  ASSERT_EQ(page_->Get("/api/pairs")->status, 200);  // the clock starts (5 s of slack)
  std::string reason;
  EXPECT_EQ(Post("not json", &reason), 400);
  EXPECT_EQ(Post(R"({"round":4,"index":0})", &reason), 400);
  EXPECT_EQ(Post(Answer(0, "up"), &reason), 422);
  EXPECT_NE(reason.find("left, right, equal or skip"), std::string::npos) << reason;
  EXPECT_EQ(Post(Answer(0, "left", 0.01, 3), &reason), 409);
  EXPECT_NE(reason.find("round 3"), std::string::npos) << reason;
  EXPECT_EQ(Post(Answer(3, "left"), &reason), 422);
  EXPECT_NE(reason.find("no pair 3"), std::string::npos) << reason;
  EXPECT_EQ(Post(Answer(0, "left", 0), &reason), 422);
  EXPECT_EQ(Post(Answer(0, "left", 600), &reason), 422);  // more than has passed
  EXPECT_NE(reason.find("do not fit"), std::string::npos) << reason;
  EXPECT_EQ(Post(R"({"round":4,"index":-1,"choice":"left","seconds":1})", &reason), 400);
  // a page of another site cannot send the page's header; a stranger has no token
  httplib::Client other("127.0.0.1", server_->port());
  other.set_default_headers({{"Authorization", "token " + server_->token()}});
  EXPECT_EQ(other.Post("/api/comparison", Answer(0, "left"), "application/json")->status, 403);
  EXPECT_EQ(stranger_->Post("/api/comparison", Answer(0, "left"), "application/json")->status, 403);
  EXPECT_TRUE(answers_.empty());
  const auto c = server_->counters();
  EXPECT_EQ(c.accepted, 0u);
  EXPECT_EQ(c.rejected, 8u);
}

TEST_F(CompareServerTest, AnAnswerIsTakenOnceWithBothStatesObservations) {
  ASSERT_EQ(page_->Get("/api/pairs")->status, 200);
  ASSERT_EQ(Post(Answer(1, "equal", 0.02)), 200);
  ASSERT_EQ(answers_.size(), 1u);
  const PairAnswer& a = answers_[0];
  EXPECT_EQ(a.round, 4u);
  EXPECT_EQ(a.index, 1);
  EXPECT_EQ(a.first, 102u);
  EXPECT_EQ(a.second, 103u);
  EXPECT_EQ(a.choice, PairChoice::kEqual);
  EXPECT_DOUBLE_EQ(a.seconds, 0.02);
  ASSERT_EQ(a.states.size(), 2u);
  EXPECT_EQ(a.states.at(102), (std::vector<float>{51.f, 1e-3f}));
  // a second tab answering the same pair: refused, nothing more handed on
  std::string reason;
  EXPECT_EQ(Post(Answer(1, "left", 0.01), &reason), 409);
  EXPECT_NE(reason.find("already answered"), std::string::npos) << reason;
  EXPECT_EQ(answers_.size(), 1u);
  EXPECT_EQ(nlohmann::json::parse(page_->Get("/api/pairs")->body)["pairs"][1]["answered"], true);
}

TEST_F(CompareServerTest, PairsAnsweredBeforeARestartStayAnswered) {
  Start({0, 2});
  const auto j = nlohmann::json::parse(page_->Get("/api/pairs")->body);
  EXPECT_EQ(j["pairs"][0]["answered"], true);
  EXPECT_EQ(j["pairs"][1]["answered"], false);
  EXPECT_EQ(j["pairs"][2]["answered"], true);
  EXPECT_EQ(Post(Answer(2, "left")), 409);
  EXPECT_TRUE(answers_.empty());
}

}  // namespace
}  // namespace clrvis
