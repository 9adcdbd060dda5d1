// The human labeler's HTTP server: the token, the map without the oracle reward, the images,
// and every kind of bad ranking refused with a 4xx and a reason while nothing is published;
// one good ranking accepted once, handed on with the observations of exactly the states it
// ranks (which the page never sees). Hardened as Jupyter's server: the URL's token traded for
// an HttpOnly, SameSite=Strict cookie by a redirect, and accepted nowhere else; a POST without
// the page's header refused (CSRF); a foreign Host refused (DNS rebinding); security headers
// on every answer; the port not shared with a second server; no listening beyond loopback
// without allow_remote.
#include "labeler/human_server.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <thread>

namespace clrvis {
namespace {

class HumanServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    HumanServerOptions options;
    options.max_body_bytes = 4096;
    auto server = HumanLabelServer::Start(
        options, [this](const ClusterRanking& r, const StateObservations& states) {
          published_.push_back(r);
          published_states_.push_back(states);
          return Status::Ok();
        });
    ASSERT_TRUE(server.ok()) << server.status().ToString();
    server_ = std::move(server).value();
    std::vector<HumanMapState> states;
    for (int i = 0; i < 50; ++i) {
      states.push_back({std::to_string(100 + i), static_cast<float>(i), static_cast<float>(-i),
                        std::vector<uint8_t>{0x89, 'P', 'N', 'G', static_cast<uint8_t>(i)},
                        std::vector<float>{0.5f * i, 1e-3f}});
    }
    server_->SetMap(2, states);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());  // no token
    page_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    page_->set_default_headers(
        {{"Authorization", "token " + server_->token()}, {"X-Requested-With", "clrvis"}});
  }
  int Post(const std::string& body, std::string* reason = nullptr) {
    auto res = page_->Post("/api/ranking", body, "application/json");
    if (!res) return -1;
    if (reason != nullptr) *reason = res->body;
    return res->status;
  }

  std::vector<ClusterRanking> published_;
  std::vector<StateObservations> published_states_;
  std::unique_ptr<HumanLabelServer> server_;
  std::unique_ptr<httplib::Client> client_, page_;  // a stranger; the page, with its token
};

TEST_F(HumanServerTest, ServesTheMapAndImagesOnlyWithTheToken) {
  EXPECT_EQ(client_->Get("/api/map")->status, 403);
  EXPECT_EQ(client_->Get("/api/map?token=wrong")->status, 403);
  auto res = page_->Get("/api/map");
  ASSERT_EQ(res->status, 200);
  const auto j = nlohmann::json::parse(res->body);
  EXPECT_EQ(j["round"], 2);
  EXPECT_EQ(j["ids"].size(), 50u);
  EXPECT_EQ(j["xy"].size(), 100u);
  EXPECT_EQ(res->body.find("reward"), std::string::npos);  // never the oracle
  EXPECT_EQ(res->body.find("0.001"), std::string::npos);   // nor the observations
  auto image = page_->Get("/api/image/105");
  ASSERT_EQ(image->status, 200);
  EXPECT_EQ(image->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(image->body.size(), 5u);
  EXPECT_EQ(static_cast<uint8_t>(image->body[4]), 5);
  EXPECT_EQ(page_->Get("/api/image/999")->status, 404);
  EXPECT_EQ(client_->Get("/api/image/105?token=x")->status, 403);
}

TEST_F(HumanServerTest, BadRankingsAreRefusedAndNothingIsPublished) {
  ASSERT_EQ(page_->Get("/api/map")->status, 200);  // the human clock starts
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  struct Case {
    std::string body;
    int status;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {"not json", 400, "not JSON"},
      {R"({"round": 2})", 400, "expected"},
      {R"({"round": 2, "clusters": [["100"], ["999"]], "seconds": 0.2})", 422, "999"},
      {R"({"round": 2, "clusters": [["100", "101"], ["101"]], "seconds": 0.2})", 422,
       "state 101 is in cluster 1 and in cluster 2"},
      {R"({"round": 2, "clusters": [["100", "101"]], "seconds": 0.2})", 422, "at least two"},
      {R"({"round": 2, "clusters": [["100"], []], "seconds": 0.2})", 422, "empty"},
      {R"({"round": 2, "clusters": [["100"], [101]], "seconds": 0.2})", 400, "strings"},
      {R"({"round": 2, "clusters": [["100"], ["101"]], "seconds": 99999})", 422, "seconds"},
      {R"({"round": 2, "clusters": [["100"], ["101"]], "seconds": -1})", 422, "seconds"},
      {R"({"round": 7, "clusters": [["100"], ["101"]], "seconds": 0.2})", 409, "round 7"},
      {std::string(5000, '['), 413, ""},
  };
  for (const Case& c : cases) {
    std::string reason;
    EXPECT_EQ(Post(c.body, &reason), c.status) << c.body.substr(0, 60);
    EXPECT_NE(reason.find(c.reason), std::string::npos) << reason;
  }
  auto wrong_token = client_->Post("/api/ranking?token=nope",
                                   R"({"round": 2, "clusters": [["100"], ["101"]],
                                       "seconds": 0.2})",
                                   "application/json");
  EXPECT_EQ(wrong_token->status, 403);
  EXPECT_TRUE(published_.empty());
  EXPECT_GE(server_->counters().rejected, 10u);
}

TEST_F(HumanServerTest, AGoodRankingIsPublishedOnce) {
  // a ranking before the map was ever shown has no human time: refused
  EXPECT_EQ(Post(R"({"round": 2, "clusters": [["100"], ["101"]], "seconds": 1})"), 422);
  ASSERT_EQ(page_->Get("/api/map")->status, 200);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const std::string good =
      R"({"round": 2, "clusters": [["100", "102"], ["110", "111", "112"]], "seconds": 0.2})";
  std::string reason;
  ASSERT_EQ(Post(good, &reason), 200) << reason;
  ASSERT_EQ(published_.size(), 1u);
  EXPECT_EQ(published_[0].round, 2u);
  EXPECT_EQ(published_[0].labeler_kind, "human");
  EXPECT_EQ(published_[0].clusters[1], (std::vector<uint64_t>{110, 111, 112}));
  EXPECT_DOUBLE_EQ(published_[0].human_seconds, 0.2);
  const StateObservations expected = {{100, {0.f, 1e-3f}},
                                      {102, {1.f, 1e-3f}},
                                      {110, {5.f, 1e-3f}},
                                      {111, {5.5f, 1e-3f}},
                                      {112, {6.f, 1e-3f}}};
  EXPECT_EQ(published_states_[0], expected);
  EXPECT_EQ(nlohmann::json::parse(reason)["implied_comparisons"], 6);
  EXPECT_EQ(Post(good), 409);  // the round is ranked
  EXPECT_EQ(published_.size(), 1u);
}

TEST_F(HumanServerTest, ServesTheBuiltInPage) {
  auto page = client_->Get("/");
  ASSERT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(page->body.find("app.js"), std::string::npos);
  auto script = client_->Get("/app.js");
  ASSERT_EQ(script->status, 200);
  EXPECT_GT(script->body.size(), 10000u);  // bundled with regl-scatterplot
  EXPECT_EQ(client_->Get("/app.css")->status, 200);
  EXPECT_EQ(client_->Get("/index.html")->body, page->body);
  EXPECT_EQ(client_->Get("/etc/passwd")->status, 404);
  EXPECT_EQ(client_->Get("/../CMakeLists.txt")->status, 404);
}

// 200 connections that send half a request and then nothing, held open: each holds only a
// thread of its own, and a real request is answered at once.
TEST_F(HumanServerTest, SlowClientsDoNotKeepARealRequestWaiting) {
  std::vector<int> slow;
  for (int i = 0; i < 200; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(server_->port()));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
    const char head[] = "GET /api/map HTTP/1.1\r\nHost: 127.0.0.1\r\n";  // and no end
    ASSERT_GT(::send(fd, head, sizeof(head) - 1, 0), 0);
    slow.push_back(fd);
  }
  const auto start = std::chrono::steady_clock::now();
  auto res = page_->Get("/api/map");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_LT(seconds, 1.0);
  // a connection that sends nothing more is ended after the read timeout (2 s), unanswered
  // (this side gives up after 30 s: the test never waits for ever)
  timeval give_up{30, 0};
  ASSERT_EQ(::setsockopt(slow[0], SOL_SOCKET, SO_RCVTIMEO, &give_up, sizeof(give_up)), 0);
  std::string answer;
  char buffer[512];
  for (ssize_t n; (n = ::recv(slow[0], buffer, sizeof(buffer), 0)) > 0;) answer.append(buffer, n);
  EXPECT_EQ(answer.find("200 OK"), std::string::npos) << answer;
  EXPECT_EQ(::recv(slow[0], buffer, sizeof(buffer), 0), 0) << "not closed by the server";
  for (int fd : slow) ::close(fd);
}

TEST_F(HumanServerTest, TheURLsTokenBecomesACookie) {
  auto opened = client_->Get(("/?token=" + server_->token()).c_str());
  ASSERT_EQ(opened->status, 303);
  EXPECT_EQ(opened->get_header_value("Location"), "/");  // the token leaves the address bar
  const std::string cookie = opened->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos) << cookie;
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos) << cookie;
  const std::string pair = cookie.substr(0, cookie.find(';'));
  auto map = client_->Get("/api/map", {{"Cookie", pair}});
  EXPECT_EQ(map->status, 200);
  auto ranking = client_->Post("/api/ranking", {{"Cookie", pair}, {"X-Requested-With", "clrvis"}},
                               "{}", "application/json");
  EXPECT_EQ(ranking->status, 400);  // authorised: the body is what is wrong
  // a wrong token in the URL, and the token anywhere but the page's address
  EXPECT_EQ(client_->Get("/?token=wrong")->status, 403);
  EXPECT_EQ(client_->Get(("/api/map?token=" + server_->token()).c_str())->status, 403);
  EXPECT_EQ(client_->Get("/api/map", {{"Cookie", "clrvis_token=wrong"}})->status, 403);
  EXPECT_GE(server_->counters().unauthorised, 3u);
}

TEST_F(HumanServerTest, APostWithoutThePagesHeaderIsRefused) {
  ASSERT_EQ(page_->Get("/api/map")->status, 200);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const std::string good = R"({"round": 2, "clusters": [["100"], ["101"]], "seconds": 0.1})";
  // what a form or a script of another site could send with the browser's cookie
  auto forged = client_->Post("/api/ranking", {{"Authorization", "token " + server_->token()}},
                              good, "application/json");
  EXPECT_EQ(forged->status, 403);
  EXPECT_NE(forged->body.find("X-Requested-With"), std::string::npos) << forged->body;
  EXPECT_TRUE(published_.empty());
  EXPECT_EQ(server_->counters().forbidden, 1u);
  EXPECT_EQ(Post(good), 200);
}

TEST_F(HumanServerTest, AForeignHostIsRefused) {
  // DNS rebinding: a page of evil.example, whose name now resolves to 127.0.0.1
  for (const char* path : {"/", "/api/map", "/app.js"}) {
    auto res = page_->Get(path, {{"Host", "evil.example:8765"}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 403) << path;
  }
  EXPECT_EQ(page_->Get("/api/map", {{"Host", "localhost:1"}})->status, 200);
  EXPECT_EQ(server_->counters().forbidden, 3u);
}

TEST_F(HumanServerTest, EveryAnswerCarriesTheSecurityHeaders) {
  for (const char* path : {"/", "/app.js", "/api/map", "/api/image/100", "/nowhere"}) {
    auto res = page_->Get(path);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->get_header_value("X-Content-Type-Options"), "nosniff") << path;
    EXPECT_EQ(res->get_header_value("X-Frame-Options"), "DENY") << path;
    EXPECT_NE(res->get_header_value("Content-Security-Policy").find("frame-ancestors 'none'"),
              std::string::npos)
        << path;
  }
  EXPECT_EQ(page_->Get("/api/map")->get_header_value("Cache-Control"), "no-store");
}

TEST_F(HumanServerTest, ThePortIsNotSharedAndRemoteListeningIsOnPurpose) {
  HumanServerOptions same;
  same.port = server_->port();
  auto second = HumanLabelServer::Start(
      same, [](const ClusterRanking&, const StateObservations&) { return Status::Ok(); });
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.status().message().find("in use"), std::string::npos)
      << second.status().ToString();
  HumanServerOptions remote;
  remote.host = "0.0.0.0";
  auto refused = HumanLabelServer::Start(
      remote, [](const ClusterRanking&, const StateObservations&) { return Status::Ok(); });
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("allow_remote"), std::string::npos);
  remote.allow_remote = true;
  auto allowed = HumanLabelServer::Start(
      remote, [](const ClusterRanking&, const StateObservations&) { return Status::Ok(); });
  ASSERT_TRUE(allowed.ok()) << allowed.status().ToString();
  EXPECT_EQ((*allowed)->token().size(), 64u);
}

}  // namespace
}  // namespace clrvis
