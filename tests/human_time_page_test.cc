// `clrvis human-time` end to end: the committed capture's second round (a real run's map and
// frames, tests/data/captures/round.mcap) served by the labeler's HTTP server, ranked in
// Debian's Chromium by the scripted person (labeler/web/tools/human_time_driver.mjs), and its
// operations converted to seconds. Checks that the page received exactly the simulated human's
// ranking, that the operations are the plan's (a survey hover per Ward cluster, the inspect
// hovers, a stroke or more per cluster) and that the seconds are the model's of those
// operations; and that a broken capture is refused with its name and changes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <sstream>

#include "core/files.h"
#include "labeler/human_time_model.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;

const std::string kCaptures = std::string(CLRVIS_SOURCE_DIR) + "/tests/data/captures/";

std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t k = 0; k < header.size() && k < cells.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

TEST(HumanTimePageTest, AScriptedPersonGivesTheSimulatedHumansRankingInTheRealPage) {
  ASSERT_EQ(access("/usr/bin/chromium", X_OK), 0)
      << "Debian's chromium is needed (deploy/install-deps.sh installs it)";
  const std::string out = ::testing::TempDir() + "/human_time_" + std::to_string(getpid());
  const std::string log = out + ".log";
  auto run =
      testing::StartClrvis("human-time " + kCaptures + "round.mcap --config " + kCaptures +
                               "reacher.yaml --rounds 1 --ranked-clusters 3 --keep --out " + out,
                           log);
  ASSERT_TRUE(run.has_value());
  ASSERT_EQ(run->Wait(300s), std::optional<int>(0)) << testing::ReadFile(log);

  const auto rows = ReadCsv(out + "/rankings.csv");
  ASSERT_EQ(rows.size(), 1u) << testing::ReadFile(out + "/rankings.csv");
  const auto& r = rows[0];
  EXPECT_EQ(r.at("env"), "reacher");
  EXPECT_EQ(r.at("round"), "1");
  EXPECT_EQ(r.at("ranked_clusters"), "3");
  EXPECT_EQ(r.at("off_plan_states"), "0") << "the page's ranking is not the simulated human's";
  // the capture's config cuts 8 Ward clusters: 8 survey hovers, then 2 per ranked cluster
  EXPECT_EQ(r.at("hovers"), "14");
  EXPECT_GE(std::stoi(r.at("strokes")), 3);
  // New cluster twice, the order box, Submit (and a mode button for each remove stroke pair)
  EXPECT_GE(std::stoi(r.at("clicks")), 4);
  EXPECT_GT(std::stod(r.at("stroke_px")), 0);

  // the seconds are the model's of the operations the driver recorded
  auto text = ReadFileUpTo(out + "/ranking_0.result.json", 1 << 24);
  ASSERT_TRUE(text.ok()) << text.status().ToString();
  auto operations = OperationsFromJson(*text, "result");
  ASSERT_TRUE(operations.ok()) << operations.status().ToString();
  const HumanTime t = ModelHumanTime(*operations, 3, KlmConstants{});
  EXPECT_NEAR(std::stod(r.at("seconds")), t.Total(), 0.01);
  EXPECT_EQ(std::stoi(r.at("hovers")), t.hovers);
  EXPECT_EQ(std::stoi(r.at("strokes")), t.strokes);

  const auto table = ReadCsv(out + "/table.csv");
  ASSERT_EQ(table.size(), 1u);
  EXPECT_EQ(table[0].at("ranked_clusters"), "3");
  EXPECT_EQ(table[0].at("rankings"), "1");
  EXPECT_NEAR(std::stod(table[0].at("mean_s")), t.Total(), 0.05);
  // the build that made it, for results/README.md's table of builds
  EXPECT_EQ(testing::ReadFile(out + "/build.txt").rfind("commit ", 0), 0u);

  // a capture that is not one: exit 2, named, nothing written
  const std::string bad = out + "/not_a_capture.mcap";
  std::ofstream(bad) << "hello";
  const std::string bad_out = out + "/bad";
  auto refused = testing::StartClrvis(
      "human-time " + bad + " --config " + kCaptures + "reacher.yaml --out " + bad_out, log);
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->Wait(60s), std::optional<int>(2));
  EXPECT_NE(testing::ReadFile(log).find("not_a_capture.mcap"), std::string::npos);
  EXPECT_FALSE(PathExists(bad_out));
}

// --compare: the scripted person answers DRLHP's pairs of both rounds on the comparison page as
// the noise-free teacher would (the server checks each answer against the plan); a comparison
// is two looks and a click: 3 M + P + 2 B = 5.35 s with CMN's operator times
TEST(HumanTimePageTest, AScriptedPersonAnswersDrlhpsPairsOnTheComparisonPage) {
  ASSERT_EQ(access("/usr/bin/chromium", X_OK), 0) << "Debian's chromium is needed";
  const std::string out = ::testing::TempDir() + "/compare_time_" + std::to_string(getpid());
  const std::string log = out + ".log";
  auto run = testing::StartClrvis("human-time " + kCaptures + "round.mcap --config " + kCaptures +
                                      "reacher.yaml --compare --pairs 6 --out " + out,
                                  log);
  ASSERT_TRUE(run.has_value());
  ASSERT_EQ(run->Wait(300s), std::optional<int>(0)) << testing::ReadFile(log);
  const auto rows = ReadCsv(out + "/comparisons.csv");
  ASSERT_EQ(rows.size(), 2u) << testing::ReadFile(out + "/comparisons.csv");
  for (const auto& r : rows) {
    EXPECT_EQ(r.at("pairs"), "6");
    EXPECT_EQ(r.at("off_plan"), "0") << "the page's answers are not the teacher's";
    EXPECT_EQ(r.at("looks"), "12");
    EXPECT_EQ(r.at("clicks"), "6");
    EXPECT_GT(std::stod(r.at("pointer_px")), 0);
    EXPECT_NEAR(std::stod(r.at("seconds_per_comparison")), 5.35, 1e-9);
  }
  const auto table = ReadCsv(out + "/compare_table.csv");
  ASSERT_EQ(table.size(), 1u);
  EXPECT_EQ(table[0].at("rounds"), "2");
  EXPECT_NEAR(std::stod(table[0].at("mean_s")), 5.35, 1e-9);
  EXPECT_EQ(testing::ReadFile(out + "/build.txt").rfind("commit ", 0), 0u);
}

}  // namespace
}  // namespace clrvis
