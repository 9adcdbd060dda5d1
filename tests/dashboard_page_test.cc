// The run's dashboard in a real browser, on a live run: an oracle PPO run first (the
// baseline), then `clrvis run --oracle-baseline` on a short Reacher config; while the run runs,
// deploy/dashboard/page/test/dashboard_driver.mjs opens the link the launcher printed in Debian's
// Chromium and reads back what the page shows once it has a feedback round and a map, after
// updating by itself. What it shows must be the run's real numbers: the env steps of the rounds it
// drew are rows of the run's metrics.csv, the map is the run's latest map file with every state
// drawn and coloured by the learned reward, the oracle baseline's final return is the mean of
// its last 10 updates, and every node (learner, embedder, labeler, actor) is listed with its
// host. The same server refuses a request without the token, one for a foreign Host, and any
// POST. The screenshot is kept in the build tree (tests/artifacts/dashboard.png).
#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "core/files.h"
#include "core/host_name.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;

// the values of column `name` of a CSV file's rows
std::vector<double> Column(const std::string& path, const std::string& name) {
  std::istringstream in(ReadFile(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) header.push_back(f);
  const auto it = std::find(header.begin(), header.end(), name);
  std::vector<double> out;
  if (it == header.end()) return out;
  const size_t c = static_cast<size_t>(it - header.begin());
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    if (c < f.size()) out.push_back(std::strtod(f[c].c_str(), nullptr));
  }
  return out;
}

TEST(DashboardPageTest, ShowsTheLiveRunsRealNumbers) {
  ASSERT_EQ(access("/usr/bin/chromium", X_OK), 0)
      << "Debian's chromium is needed (deploy/install-deps.sh installs it)";
  const std::string artifacts = std::string(CLRVIS_BINARY_DIR) + "/tests/artifacts";
  ASSERT_TRUE(MakeDirectories(artifacts).ok());
  const std::string base = ::testing::TempDir() + "/dashboard_" + std::to_string(getpid());
  std::system(("rm -rf " + base + " && mkdir -p " + base).c_str());

  // the baseline: 8 PPO updates on the oracle reward
  auto oracle = testing::StartClrvis(
      "oracle --env reacher --steps 16384 --frames 0 --out " + base + "/oracle",
      base + "/oracle.log");
  ASSERT_TRUE(oracle.has_value());
  ASSERT_EQ(oracle->Wait(300s), std::optional<int>(0)) << ReadFile(base + "/oracle.log");

  testing::ShortRun config;
  // the dashboard ends with the run, and the page must poll it twice more (2 s apart) after it
  // first shows a round and a map: 4 rounds (11 s here) left too little of the run for that
  // (the driver timed out in 2 of 6 tries), 8 leave it about 10 s
  config.rounds = 8;
  config.domain = testing::UniqueDomainId();
  std::ofstream(base + "/run.yaml") << testing::ShortRunConfig(config);
  const std::string run_dir = base + "/run";
  const std::string launcher_log = base + "/launcher.log";
  ChildProcess run = testing::StartRun(
      base + "/run.yaml --out " + run_dir + " --oracle-baseline " + base + "/oracle", launcher_log);

  // the link the launcher printed, with its token
  std::smatch link;
  const std::regex printed(R"(run: dashboard (http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]+)))");
  std::string log;
  for (auto deadline = std::chrono::steady_clock::now() + 60s;
       std::chrono::steady_clock::now() < deadline; std::this_thread::sleep_for(100ms)) {
    log = ReadFile(launcher_log);
    if (std::regex_search(log, link, printed)) break;
  }
  ASSERT_FALSE(link.empty()) << log;
  const std::string url = link[1], token = link[3];
  const int port = std::stoi(link[2]);

  // the server's rules, as a script (not the page) meets them
  httplib::Client http("127.0.0.1", port);
  auto refused = http.Get("/api/state");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  auto foreign =
      http.Get("/api/state", {{"Host", "evil.example:80"}, {"Authorization", "token " + token}});
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->status, 403);
  auto posted =
      http.Post("/api/state", {{"Authorization", "token " + token}}, "{}", "application/json");
  ASSERT_TRUE(posted);
  EXPECT_EQ(posted->status, 405);
  auto state = http.Get("/api/state", {{"Authorization", "token " + token}});
  ASSERT_TRUE(state);
  EXPECT_EQ(state->status, 200);
  EXPECT_EQ(state->get_header_value("Cache-Control"), "no-store");
  EXPECT_FALSE(state->get_header_value("Content-Security-Policy").empty());
  EXPECT_TRUE(nlohmann::json::parse(state->body, nullptr, false).is_object()) << state->body;

  const std::string result_file = base + "/result.json";
  auto driver = testing::StartProcess(
      {CLRVIS_NODE,
       std::string(CLRVIS_SOURCE_DIR) + "/deploy/dashboard/page/test/dashboard_driver.mjs", "--url",
       url, "--screenshot", artifacts + "/dashboard.png", "--out", result_file});
  ASSERT_TRUE(driver.has_value());
  EXPECT_EQ(driver->Wait(300s), std::optional<int>(0)) << ReadFile(result_file) << "\n"
                                                       << ReadFile(launcher_log);
  ASSERT_EQ(run.Wait(300s), std::optional<int>(0)) << ReadFile(launcher_log);

  const nlohmann::json shown = nlohmann::json::parse(ReadFile(result_file), nullptr, false);
  ASSERT_TRUE(shown.is_object()) << ReadFile(result_file);
  // the rounds it drew are the run's rounds (the run went on after: a prefix of them)
  const std::vector<double> steps = Column(run_dir + "/metrics.csv", "env_steps");
  const std::vector<double> returns = Column(run_dir + "/metrics.csv", "oracle_return");
  ASSERT_GE(shown["rounds"].size(), 1u);
  ASSERT_LE(shown["rounds"].size(), steps.size());
  for (size_t k = 0; k < shown["rounds"].size(); ++k) {
    EXPECT_DOUBLE_EQ(shown["rounds"][k].get<double>(), steps[k]) << k;
    EXPECT_NEAR(shown["returns"][k].get<double>(), returns[k], 1e-9) << k;
  }
  EXPECT_GT(shown["curve_points"].get<int>(), 0);
  // the map: the run's map file of that round, every state drawn
  char name[32];
  std::snprintf(name, sizeof(name), "/maps/round_%03d.csv", shown["map_round"].get<int>());
  const std::vector<double> xs = Column(run_dir + name, "x");
  EXPECT_EQ(shown["map_points"].get<size_t>(), xs.size());
  EXPECT_EQ(shown["map_states"].get<size_t>(), xs.size());
  if (shown["map_round"].get<int>() > 0) {  // joined with a reward model: learned rewards
    EXPECT_EQ(shown["learned_shown"].get<size_t>(), xs.size());
  }
  // the baseline: its curve and the mean of its last 10 updates
  const std::vector<double> oracle_returns = Column(base + "/oracle/curve.csv", "oracle_return");
  ASSERT_GE(oracle_returns.size(), 8u);
  double sum = 0;
  const size_t n = std::min<size_t>(10, oracle_returns.size());
  for (size_t k = oracle_returns.size() - n; k < oracle_returns.size(); ++k)
    sum += oracle_returns[k];
  EXPECT_NEAR(shown["oracle_final"].get<double>(), sum / static_cast<double>(n), 1e-6);
  EXPECT_EQ(shown["oracle_points"].get<size_t>(), oracle_returns.size());
  // every node, with its host
  const std::set<std::string> roles(shown["roles"].begin(), shown["roles"].end());
  for (const char* role : {"learner", "embedder", "labeler", "actor"}) {
    EXPECT_TRUE(roles.count(role)) << role << " " << shown["roles"];
  }
  EXPECT_NE(std::find(shown["hosts"].begin(), shown["hosts"].end(), HostName()),
            shown["hosts"].end())
      << shown["hosts"];
  EXPECT_NE(shown["run_text"].get<std::string>().find("reacher"), std::string::npos);
  std::system(("rm -rf " + base).c_str());
}

// The labeling page of a human-labelled run and its dashboard, both on 127.0.0.1, in two tabs of
// one browser (deploy/dashboard/page/test/two_pages_driver.mjs): each one's API answers 200 after
// the other was opened, either way round (each server's cookie has a name of its own; with one
// name, the second page's cookie replaced the first's and the labeling page answered 403).
std::string Link(const std::string& log_file, const std::regex& pattern) {
  std::smatch m;
  for (auto deadline = std::chrono::steady_clock::now() + 120s;
       std::chrono::steady_clock::now() < deadline; std::this_thread::sleep_for(100ms)) {
    const std::string log = ReadFile(log_file);
    if (std::regex_search(log, m, pattern)) return m[1];
  }
  return "";
}

TEST(DashboardPageTest, ThePageAndTheDashboardWorkSideBySideInOneBrowser) {
  ASSERT_EQ(access("/usr/bin/chromium", X_OK), 0)
      << "Debian's chromium is needed (deploy/install-deps.sh installs it)";
  const std::string base = ::testing::TempDir() + "/two_pages_" + std::to_string(getpid());
  std::system(("rm -rf " + base + " && mkdir -p " + base).c_str());
  testing::ShortRun config;
  config.labeler = "{kind: human}";
  config.domain = testing::UniqueDomainId() + 1;
  std::ofstream(base + "/run.yaml") << testing::ShortRunConfig(config);
  const std::string launcher_log = base + "/launcher.log";
  ChildProcess run = testing::StartRun(base + "/run.yaml --out " + base + "/run", launcher_log);
  const std::string page =
      Link(launcher_log,
           std::regex(R"(run: labeler: [^\n]*(http://127\.0\.0\.1:\d+/\?token=[0-9a-f]+))"));
  const std::string dashboard = Link(
      launcher_log, std::regex(R"(run: dashboard (http://127\.0\.0\.1:\d+/\?token=[0-9a-f]+))"));
  ASSERT_FALSE(page.empty()) << ReadFile(launcher_log);
  ASSERT_FALSE(dashboard.empty()) << ReadFile(launcher_log);

  const std::string result_file = base + "/two_pages.json";
  auto driver = testing::StartProcess(
      {CLRVIS_NODE,
       std::string(CLRVIS_SOURCE_DIR) + "/deploy/dashboard/page/test/two_pages_driver.mjs",
       "--page", page, "--dashboard", dashboard, "--out", result_file});
  ASSERT_TRUE(driver.has_value());
  EXPECT_EQ(driver->Wait(300s), std::optional<int>(0)) << ReadFile(result_file) << "\n"
                                                       << ReadFile(launcher_log);
  const nlohmann::json shown = nlohmann::json::parse(ReadFile(result_file), nullptr, false);
  ASSERT_TRUE(shown.is_object()) << ReadFile(result_file);
  for (const char* k : {"page", "dashboard", "page_again", "dashboard_after"}) {
    EXPECT_EQ(shown.value(k, 0), 200) << k << ": " << shown.dump();
  }
  EXPECT_EQ(shown["cookies"].size(), 2u) << shown.dump();  // one of each server's
  run.Signal(SIGINT);  // the person never ranks: the run is stopped
  EXPECT_TRUE(run.Wait(120s).has_value()) << ReadFile(launcher_log);
  std::system(("rm -rf " + base).c_str());
}

}  // namespace
}  // namespace clrvis
