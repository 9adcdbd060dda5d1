// The break-even analysis on made-up results: the crossing interpolated in log budget, bounds
// where it lies outside the budgets run, a bootstrap interval around it that narrows with less
// spread, the share of resamples with the modelled time below it, the same numbers every time,
// and the human-time table read by env with clear errors.
#include "deploy/experiment/break_even.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "deploy/experiment/rows_for_tests.h"

namespace clrvis::cli {
namespace {

TEST(BreakEvenTest, TheCrossingIsInterpolatedInLogBudget) {
  const std::vector<int> budgets = {10, 100};
  // halfway between the means in log space: sqrt(10 * 100) comparisons, 3 s each
  const BoundedSeconds s = CrossingSeconds(budgets, {-2.0, -1.0}, -1.5, 3.0);
  EXPECT_EQ(s.kind, BoundedSeconds::Kind::kValue);
  EXPECT_NEAR(s.seconds, 3.0 * std::sqrt(1000.0), 1e-9);
  const BoundedSeconds below = CrossingSeconds(budgets, {-2.0, -1.0}, -3.0, 3.0);
  EXPECT_EQ(below.kind, BoundedSeconds::Kind::kBelow);
  EXPECT_DOUBLE_EQ(below.seconds, 30);
  EXPECT_EQ(below.Text(), "<= 30");
  const BoundedSeconds above = CrossingSeconds(budgets, {-2.0, -1.0}, -0.5, 3.0);
  EXPECT_EQ(above.kind, BoundedSeconds::Kind::kAbove);
  EXPECT_EQ(above.Text(), "> 300");
  // not monotone: the first budget whose return reaches the target
  const BoundedSeconds first = CrossingSeconds({10, 30, 100}, {-2.0, -1.0, -1.8}, -1.5, 3.0);
  EXPECT_EQ(first.kind, BoundedSeconds::Kind::kValue);
  EXPECT_GT(first.seconds, 30);
  EXPECT_LT(first.seconds, 90);
}

std::vector<Row> Rows(double spread) {
  std::vector<Row> rows;
  auto add = [&rows](ExperimentMethod m, int seed, double final_return) {
    for (int round = -1; round < 3; ++round) {
      // the last round's return is the final one; earlier rounds are lower
      rows.push_back(ReturnRow(m, seed, round, 0, round == 2 ? final_return : final_return - 1));
    }
  };
  for (int seed = 0; seed < 5; ++seed) {
    const double noise = spread * (seed - 2);
    add(ExperimentMethod::DrlhpPerRound(10), seed, -3.0 + noise);
    add(ExperimentMethod::DrlhpPerRound(30), seed, -2.0 + noise);
    add(ExperimentMethod::DrlhpPerRound(100), seed, -1.0 + noise);
    add(ExperimentMethod::Clrvis(4), seed, -2.5 + noise);
    add(ExperimentMethod::Clrvis(12), seed, -0.5 + noise);
  }
  return rows;
}

TEST(BreakEvenTest, EachMGetsItsBreakEvenTimeWithAnInterval) {
  const std::map<int, double> modelled = {{4, 40.0}, {12, 150.0}};
  const BreakEven b = AnalyseBreakEven(Rows(0.2), modelled, 3.0, 500);
  ASSERT_TRUE(b.problem.empty()) << b.problem;
  ASSERT_EQ(b.drlhp.size(), 3u);
  EXPECT_EQ(b.drlhp[0].per_round, 10);
  EXPECT_DOUBLE_EQ(b.drlhp[2].seconds_per_round, 300);
  EXPECT_NEAR(b.drlhp[1].mean, -2.0, 1e-12);
  ASSERT_EQ(b.clrvis.size(), 2u);
  const MResult& m4 = b.clrvis[0];
  EXPECT_EQ(m4.ranked_clusters, 4);
  EXPECT_NEAR(m4.mean, -2.5, 1e-12);
  // -2.5 is halfway from 10 to 30 comparisons in log space: 3 * sqrt(300) = 52 s
  EXPECT_EQ(m4.break_even.kind, BoundedSeconds::Kind::kValue);
  EXPECT_NEAR(m4.break_even.seconds, 3.0 * std::sqrt(300.0), 1e-9);
  EXPECT_LT(m4.low.seconds, m4.break_even.seconds);
  EXPECT_GT(m4.high.seconds, m4.break_even.seconds);
  // modelled 40 s < 52 s: CLRVis ahead in most resamples
  EXPECT_GT(m4.p_cheaper, 0.5);
  // M = 12 beats every budget run: only a bound
  const MResult& m12 = b.clrvis[1];
  EXPECT_EQ(m12.break_even.kind, BoundedSeconds::Kind::kAbove);
  EXPECT_DOUBLE_EQ(m12.break_even.seconds, 300);
  EXPECT_NEAR(m12.p_cheaper, 1.0, 1e-12);
  EXPECT_NEAR(m4.p_cheaper + m4.p_dearer, 1.0, 0.05);  // the crossing is inside the budgets
  // a modelled time beyond the largest budget, against a bound: unknown, and said so
  const BreakEven beyond = AnalyseBreakEven(Rows(0.2), {{12, 400.0}}, 3.0, 200);
  EXPECT_EQ(beyond.clrvis[1].p_cheaper, 0);
  EXPECT_EQ(beyond.clrvis[1].p_dearer, 0);
  EXPECT_NE(BreakEvenSection(beyond, 3.0).find("beyond the budgets run"), std::string::npos);

  // less spread over seeds, a narrower interval; the same numbers from the same inputs
  const BreakEven tight = AnalyseBreakEven(Rows(0.02), modelled, 3.0, 500);
  EXPECT_LT(tight.clrvis[0].high.seconds - tight.clrvis[0].low.seconds,
            m4.high.seconds - m4.low.seconds);
  const BreakEven again = AnalyseBreakEven(Rows(0.2), modelled, 3.0, 500);
  EXPECT_EQ(again.clrvis[0].low.seconds, m4.low.seconds);
  EXPECT_EQ(again.clrvis[0].high.seconds, m4.high.seconds);
  EXPECT_EQ(again.clrvis[0].p_cheaper, m4.p_cheaper);

  const std::string section = BreakEvenSection(b, 3.0);
  EXPECT_NE(section.find("| 4 | 5 | -2.500"), std::string::npos) << section;
  EXPECT_NE(section.find("> 300"), std::string::npos) << section;
  // no model for an M: said so, not guessed
  const BreakEven unmodelled = AnalyseBreakEven(Rows(0.2), {}, 3.0, 100);
  EXPECT_TRUE(std::isnan(unmodelled.clrvis[0].modelled_seconds));
  EXPECT_NE(BreakEvenSection(unmodelled, 3.0).find("no model"), std::string::npos);
}

TEST(BreakEvenTest, TooFewBudgetsIsSaid) {
  std::vector<Row> rows;
  for (const Row& r : Rows(0.1)) {
    if (!(r.method == ExperimentMethod::DrlhpPerRound(30)) &&
        !(r.method == ExperimentMethod::DrlhpPerRound(100))) {
      rows.push_back(r);
    }
  }
  const BreakEven b = AnalyseBreakEven(rows, {}, 3.0, 100);
  EXPECT_NE(b.problem.find("fewer than two DRLHP budgets"), std::string::npos);
  EXPECT_NE(BreakEvenSection(b, 3.0).find("No analysis"), std::string::npos);
}

TEST(BreakEvenTest, TheHumanTimeTableIsReadByEnv) {
  const std::string path = ::testing::TempDir() + "/table_" + std::to_string(getpid()) + ".csv";
  std::ofstream(path) << "env,ranked_clusters,rankings,mean_s,sd_s,median_s,min_s,max_s\n"
                         "reacher,4,3,120.5,1,1,1,1\nreacher,12,3,240,1,1,1,1\n"
                         "swimmer,4,3,99,1,1,1,1\n";
  auto seconds = ReadRankingSeconds(path, "reacher");
  ASSERT_TRUE(seconds.ok()) << seconds.status().ToString();
  EXPECT_EQ(seconds->size(), 2u);
  EXPECT_DOUBLE_EQ(seconds->at(4), 120.5);
  EXPECT_FALSE(ReadRankingSeconds(path, "hopper").ok());
  const std::string header = "env,ranked_clusters,rankings,mean_s,sd_s,median_s,min_s,max_s\n";
  std::ofstream(path) << header << "reacher,four,3,1,1,1,1,1\n";
  auto bad = ReadRankingSeconds(path, "reacher");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find(":2: field 'ranked_clusters'"), std::string::npos)
      << bad.status().ToString();
  std::ofstream(path) << header << "reacher,4,3,0,0,0,0,0\n";
  EXPECT_NE(ReadRankingSeconds(path, "reacher").status().message().find("positive mean_s"),
            std::string::npos);
  std::ofstream(path) << header << "reacher,4,3,1,1,1,1,1\nreacher,4,3,2,1,1,1,1\n";
  EXPECT_NE(ReadRankingSeconds(path, "reacher").status().message().find("a second row"),
            std::string::npos);
  std::ofstream(path) << "env,ranked_clusters,rankings,mean_s\nreacher,4,3,1\n";
  EXPECT_NE(ReadRankingSeconds(path, "reacher").status().message().find(":1: expected the header"),
            std::string::npos);
}

}  // namespace
}  // namespace clrvis::cli
