// The human ranking log: what the writer appends the reader gives back (the ranked states'
// observations to the bit), rankings of a round are found (older logs' "round" too, and their
// records without states), a torn last line is left out, and a malformed line is an error
// naming its file and line.
#include "core/ranking_log.h"

#include <gtest/gtest.h>

#include <fstream>

namespace clrvis {
namespace {

std::string TempPath(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::remove(path.c_str());
  return path;
}

ClusterRanking Ranking(uint32_t round, double seconds) {
  ClusterRanking r;
  r.round = round;
  r.labeler_id = "human-0";
  r.labeler_kind = "human";
  r.human_seconds = seconds;
  r.clusters = {{1, 2}, {3}, {(uint64_t{1} << 40) + 7}};
  return r;
}

// an observation per ranked state, with values whose decimal text is long
StateObservations StatesOf(const ClusterRanking& r) {
  StateObservations states;
  float x = 0.1f;
  for (const auto& cluster : r.clusters) {
    for (uint64_t id : cluster) {
      states[id] = {x, -x / 3, 1e-30f, 3.4e38f};
      x *= 1.7f;
    }
  }
  return states;
}

TEST(RankingLogTest, WhatIsAppendedIsReadBack) {
  const std::string path = TempPath("ranking_log_roundtrip.jsonl");
  {
    auto log = std::move(RankingLogWriter::Open(path, "reacher")).value();
    ASSERT_TRUE(log->Append(Ranking(0, 41.5), StatesOf(Ranking(0, 41.5))).ok());
    StateObservations missing = StatesOf(Ranking(1, 37));
    missing.erase(3);
    EXPECT_EQ(log->Append(Ranking(1, 37), missing).code(), StatusCode::kInvalidArgument);
    ASSERT_TRUE(log->Append(Ranking(1, 37), StatesOf(Ranking(1, 37))).ok());  // not poisoned
  }
  auto records = ReadRankingLog(path);
  ASSERT_TRUE(records.ok()) << records.status().ToString();
  ASSERT_EQ(records->size(), 2u);
  EXPECT_EQ((*records)[0].round, std::optional<uint32_t>(0));
  EXPECT_EQ((*records)[0].env, "reacher");
  EXPECT_EQ((*records)[0].labeler_id, "human-0");
  EXPECT_EQ((*records)[0].human_seconds, 41.5);
  EXPECT_EQ((*records)[0].clusters, Ranking(0, 41.5).clusters);  // 64-bit ids exactly
  EXPECT_EQ((*records)[0].states, StatesOf(Ranking(0, 41.5)));   // floats exactly
  EXPECT_EQ((*records)[1].line, 2);

  auto of_round = LoggedRankingsOf(path, 1);
  ASSERT_TRUE(of_round.ok());
  ASSERT_EQ(of_round->size(), 1u);
  const ClusterRanking& ranking = (*of_round)[0].ranking;
  EXPECT_EQ(ranking.round, 1u);
  EXPECT_EQ(ranking.labeler_kind, "human");
  EXPECT_EQ(ranking.human_seconds, 37);
  EXPECT_TRUE(ranking.Validate().ok());
  EXPECT_EQ((*of_round)[0].states, StatesOf(Ranking(1, 37)));
  EXPECT_TRUE(LoggedRankingsOf(path, 2)->empty());
}

// a crash while a line was written leaves it unterminated: never acknowledged, left out;
// logs written before the rename say "iteration"
TEST(RankingLogTest, ATornTailIsLeftOutAndOldLogsAreRead) {
  const std::string path = TempPath("ranking_log_torn.jsonl");
  std::ofstream(path) << R"({"iteration":3,"human_seconds":20,"clusters":[[1],[2]]})"
                         "\n\n"
                      << R"({"round":4,"human_seconds":2)";
  auto records = ReadRankingLog(path);
  ASSERT_TRUE(records.ok()) << records.status().ToString();
  ASSERT_EQ(records->size(), 1u);
  EXPECT_EQ((*records)[0].round, std::optional<uint32_t>(3));
  ASSERT_EQ(LoggedRankingsOf(path, 3)->size(), 1u);
  EXPECT_TRUE((*LoggedRankingsOf(path, 3))[0].states.empty());  // older logs carry none
  EXPECT_TRUE(LoggedRankingsOf(path, 4)->empty());
}

TEST(RankingLogTest, AMalformedLineIsAnErrorNamingIt) {
  const std::string path = TempPath("ranking_log_bad.jsonl");
  std::ofstream(path) << R"({"round":0,"human_seconds":20,"clusters":[[1],[2]]})"
                         "\n"
                      << R"({"round":1,"human_seconds":20,"clusters":"many"})"
                         "\n";
  auto records = ReadRankingLog(path);
  ASSERT_FALSE(records.ok());
  EXPECT_NE(records.status().message().find("ranking_log_bad.jsonl:2"), std::string::npos)
      << records.status().ToString();
  EXPECT_FALSE(LoggedRankingsOf(path, 0).ok());
  for (const char* line :
       {R"({"round":-1,"human_seconds":1})", R"({"human_seconds":0})",
        R"({"human_seconds":1,"env":5})", "[1,2]",
        // states: not a list, a ranked state without one, one not ranked, twice, sizes, values
        R"({"human_seconds":1,"clusters":[[1],[2]],"states":{}})",
        R"({"human_seconds":1,"clusters":[[1],[2]],"states":[[1,[0.5]]]})",
        R"({"human_seconds":1,"clusters":[[1],[2]],"states":[[1,[0.5]],[2,[1]],[3,[1]]]})",
        R"({"human_seconds":1,"clusters":[[1],[2]],"states":[[1,[0.5]],[1,[1]]]})",
        R"({"human_seconds":1,"clusters":[[1],[2]],"states":[[1,[0.5]],[2,[1,2]]]})",
        R"({"human_seconds":1,"clusters":[[1],[2]],"states":[[1,[0.5]],[2,[1e39]]]})",
        R"({"human_seconds":1,"clusters":[[1],[2]],"states":[[1,[0.5]],[2,["x"]]]})",
        R"({"human_seconds":1,"clusters":[[1],[2]],"states":[[1,[0.5]],[2,[]]]})"}) {
    std::ofstream(path) << line << "\n";
    EXPECT_FALSE(ReadRankingLog(path).ok()) << line;
  }
  EXPECT_EQ(ReadRankingLog(TempPath("ranking_log_missing.jsonl")).status().code(),
            StatusCode::kNotFound);
}

}  // namespace
}  // namespace clrvis
