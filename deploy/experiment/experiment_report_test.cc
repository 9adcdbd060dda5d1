// The numbers `clrvis experiment` reads off its runs: means and standard errors over seeds, when
// each method first reaches a return, and the report's speed-up lines in the short-term case
// (CLRVis reaches DRLHP's best) and the long-term one (it does not: CLRVis's best is used).
#include "deploy/experiment/experiment_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "deploy/experiment/rows_for_tests.h"

namespace clrvis::cli {
namespace {

ExperimentMethod M(const std::string& name) { return *ExperimentMethod::Parse(name); }

Row R(const std::string& method, int seed, int round, double human, double ret) {
  Row r = ReturnRow(M(method), seed, round, human, ret);
  r.env_steps = 1000.0 * (round + 1);
  return r;
}

TEST(ExperimentReportTest, SummarisesOverSeedsWithTheStandardError) {
  const Summary s = Summarise({R("clrvis", 0, 0, 75, -4), R("clrvis", 1, 0, 75, -2),
                               R("clrvis", 0, 1, 150, -1), R("drlhp", 0, 0, 75, -5)});
  const Point& p = s.at(M("clrvis")).at(0);
  EXPECT_EQ(p.n, 2);
  EXPECT_DOUBLE_EQ(p.mean, -3);
  EXPECT_DOUBLE_EQ(p.human_seconds, 75);
  EXPECT_DOUBLE_EQ(p.se, 1);  // s.d. sqrt(2) over sqrt(2)
  EXPECT_EQ(s.at(M("clrvis")).at(1).n, 1);
  EXPECT_DOUBLE_EQ(s.at(M("clrvis")).at(1).se, 0);
}

TEST(ExperimentReportTest, MethodsAreInTheOrderOfTheirNumbers) {
  const Summary s = Summarise({R("oracle", 0, 0, 0, -1), R("drlhp-10000", 0, 0, 7500, -2),
                               R("drlhp-3000", 0, 0, 2250, -2), R("clrvis", 0, 0, 75, -3),
                               R("drlhp-1000", 0, 0, 750, -4), R("drlhp", 0, 0, 75, -4)});
  std::vector<std::string> order;
  for (const auto& [method, points] : s) order.push_back(method.Name());
  EXPECT_EQ(order, (std::vector<std::string>{"clrvis", "drlhp", "drlhp-1000", "drlhp-3000",
                                             "drlhp-10000", "oracle"}));
  const std::string report =
      Report({"reacher", ExperimentMode::kLong, 1, "", "", "", {}},
             {R("drlhp-10000", 0, 0, 7500, -2), R("drlhp-3000", 0, 0, 2250, -2)}, s);
  EXPECT_LT(report.find("| drlhp-3000 |"), report.find("| drlhp-10000 |")) << report;
}

TEST(ExperimentReportTest, ReachIsTheFirstRoundAtOrAboveTheTarget) {
  const Summary s =
      Summarise({R("clrvis", 0, 0, 75, -4), R("clrvis", 0, 1, 150, -2), R("clrvis", 0, 2, 225, -1),
                 R("drlhp", 0, 0, 75, -3), R("oracle", 0, 1, 0, 0)});
  const auto t = ReachSeconds(s, -2);
  EXPECT_DOUBLE_EQ(t.at(M("clrvis")).seconds, 150);
  EXPECT_FALSE(t.at(M("clrvis")).first_round);
  EXPECT_TRUE(std::isnan(t.at(M("drlhp")).seconds));
  EXPECT_EQ(t.count(M("oracle")), 0u);  // not a feedback method
  // reached at the first round: all that is known is "at most that long"
  EXPECT_TRUE(ReachSeconds(s, -5).at(M("clrvis")).first_round);
  // the x = 0 point (the initial policy) is never a reach, nor a round of the report
  std::vector<Row> rows = {R("clrvis", 0, kBeforeFeedback, 0, -1), R("clrvis", 0, 0, 75, -4),
                           R("clrvis", 0, 1, 150, -2), R("drlhp", 0, kBeforeFeedback, 0, -1),
                           R("drlhp", 0, 0, 75, -3)};
  const Summary with_start = Summarise(rows);
  EXPECT_DOUBLE_EQ(ReachSeconds(with_start, -2).at(M("clrvis")).seconds, 150);
  EXPECT_TRUE(std::isnan(ReachSeconds(with_start, -1.5).at(M("clrvis")).seconds));
  ReportInfo info;
  info.env = "reacher";
  info.mode = ExperimentMode::kLong;
  EXPECT_NE(Report(info, rows, with_start).find("| clrvis | 2 | 150 |"), std::string::npos)
      << Report(info, rows, with_start);
}

TEST(ExperimentReportTest, ShortTermSpeedUpAtDrlhpsBest) {
  // DRLHP's best (-2) is reached by DRLHP at 300 s and by CLRVis at 150 s: 2x
  const std::vector<Row> rows = {R("clrvis", 0, 0, 75, -4),  R("clrvis", 0, 1, 150, -2),
                                 R("clrvis", 0, 2, 225, -1), R("clrvis", 0, 3, 300, -1),
                                 R("drlhp", 0, 0, 75, -5),   R("drlhp", 0, 1, 150, -4),
                                 R("drlhp", 0, 2, 225, -3),  R("drlhp", 0, 3, 300, -2)};
  const std::string report =
      Report({"reacher", ExperimentMode::kShort, 1, "", "", "", {}}, rows, Summarise(rows));
  EXPECT_NE(report.find("DRLHP's best mean return (drlhp): -2."), std::string::npos) << report;
  EXPECT_NE(report.find("| clrvis | 150 |"), std::string::npos) << report;
  EXPECT_NE(report.find("| drlhp | 300 |"), std::string::npos) << report;
  EXPECT_NE(report.find("Speed-up in human time (drlhp / clrvis): 2.00x"), std::string::npos)
      << report;
  EXPECT_EQ(report.find("CLRVis's best mean return"), std::string::npos) << report;
}

TEST(ExperimentReportTest, LongTermSpeedUpAtClrvissBestWhenItNeverReachesDrlhps) {
  // CLRVis stops at -1.5 after 225 s; drlhp-3000 gets to -1 after 9000 s but passes -1.5 at
  // 4500 s, drlhp-1000 at 3000 s: the speed-up at CLRVis's best is 3000 / 225
  const std::vector<Row> rows = {
      R("clrvis", 0, 0, 75, -4),          R("clrvis", 0, 1, 150, -2),
      R("clrvis", 0, 2, 225, -1.5),       R("drlhp-1000", 0, 0, 750, -5),
      R("drlhp-1000", 0, 1, 3000, -1.4),  R("drlhp-3000", 0, 0, 2250, -3),
      R("drlhp-3000", 0, 1, 4500, -1.45), R("drlhp-3000", 0, 2, 9000, -1)};
  const std::string report =
      Report({"reacher", ExperimentMode::kLong, 1, "", "", "", {}}, rows, Summarise(rows));
  EXPECT_NE(report.find("(long-term, 1 seeds)"), std::string::npos) << report;
  EXPECT_NE(report.find("DRLHP's best mean return (drlhp-3000): -1."), std::string::npos) << report;
  EXPECT_NE(report.find("| clrvis | never |"), std::string::npos) << report;
  EXPECT_NE(report.find("CLRVis's best mean return: -1.5."), std::string::npos) << report;
  EXPECT_NE(report.find("Speed-up in human time (drlhp-1000 / clrvis): 13.33x"), std::string::npos)
      << report;
}

TEST(ExperimentReportTest, AFirstRoundReachMakesTheSpeedUpABound) {
  // DRLHP's first point (2250 s) is already above CLRVis's best: it needed at most 2250 s
  const std::vector<Row> rows = {R("clrvis", 0, 0, 75, -4), R("clrvis", 0, 1, 150, -2),
                                 R("drlhp-3000", 0, 0, 2250, -1.8),
                                 R("drlhp-3000", 0, 1, 4500, -1)};
  const std::string report =
      Report({"reacher", ExperimentMode::kLong, 1, "", "", "", {}}, rows, Summarise(rows));
  EXPECT_NE(report.find("| drlhp-3000 | <= 2250 (its first round) |"), std::string::npos) << report;
  EXPECT_NE(report.find("Speed-up in human time (drlhp-3000 / clrvis): <= 15.00x"),
            std::string::npos)
      << report;
}

TEST(ExperimentReportTest, AgreementIsAveragedOverTheRoundsThatHaveIt) {
  std::vector<Row> rows = {R("clrvis", 0, 0, 75, -4), R("clrvis", 0, 1, 150, -2),
                           R("clrvis", 0, 2, 225, -1)};
  rows[1].heldout_agreement = 0.8;
  rows[1].heldout_agreement_top = 0.4;
  rows[2].heldout_agreement = 0.9;
  rows[2].heldout_agreement_top = 0.6;  // round 0 has none (NaN): left out
  const std::string report =
      Report({"reacher", ExperimentMode::kShort, 1, "", "", "", {}}, rows, Summarise(rows));
  EXPECT_NE(report.find("| clrvis | 0.850 | 0.500 |"), std::string::npos) << report;
}

// The short-term report's statistics: final returns per method, the bootstrap interval of the
// mean difference over the rounds every seed of both has, Welch's test, and the H1 verdict
TEST(ExperimentReportTest, TheShortTermReportTestsH1) {
  auto rows_with = [](double clrvis_ahead) {
    std::vector<Row> rows;
    for (int seed = 0; seed < 4; ++seed) {
      const double noise = 0.1 * ((seed * 7) % 5 - 2);
      for (int round = 0; round < 3; ++round) {
        rows.push_back(
            R("clrvis", seed, round, 75.0 * (round + 1), -3 + round + clrvis_ahead + noise));
        rows.push_back(R("drlhp", seed, round, 75.0 * (round + 1), -3 + round - noise));
      }
    }
    rows.push_back(R("clrvis", 0, 3, 300, 5));  // a round only one seed has: off the grid
    return rows;
  };
  ReportInfo info;
  info.env = "reacher";
  info.mode = ExperimentMode::kShort;
  std::vector<Row> rows = rows_with(1.0);
  const std::string ahead = Report(info, rows, Summarise(rows));
  EXPECT_NE(ahead.find("## Statistics: CLRVis against DRLHP at equal human time"),
            std::string::npos);
  EXPECT_NE(ahead.find("Final return (round 2)"), std::string::npos) << ahead;
  EXPECT_NE(ahead.find("Mean over the 3 rounds"), std::string::npos) << ahead;
  EXPECT_NE(ahead.find("Welch's one-sided t-test"), std::string::npos);
  // beside them, the same paired by seed (the seeds both methods ran)
  EXPECT_NE(ahead.find("Paired by seed (a seed's two runs share their env seed and initial "
                       "policy; "),
            std::string::npos)
      << ahead;
  EXPECT_NE(ahead.find("the paired one-sided t-test of the final returns: t = "), std::string::npos)
      << ahead;
  EXPECT_NE(ahead.find("**H1 (CLRVis recovers better rewards than DRLHP with the same labeling "
                       "time) holds at 95%**"),
            std::string::npos)
      << ahead;
  rows = rows_with(0.0);
  const std::string level = Report(info, rows, Summarise(rows));
  EXPECT_NE(level.find("does not hold at 95%"), std::string::npos) << level;
  info.mode = ExperimentMode::kLong;  // human times differ between the methods: no equal-time grid
  EXPECT_EQ(Report(info, rows, Summarise(rows)).find("## Statistics"), std::string::npos);
}

// rows of `methods` over 4 seeds and 3 rounds of equal human time, each `ahead` by its offset
std::vector<Row> EqualTimeRows(const std::vector<std::pair<std::string, double>>& methods) {
  std::vector<Row> rows;
  for (int seed = 0; seed < 4; ++seed) {
    const double noise = 0.1 * ((seed * 7) % 5 - 2);
    for (int round = 0; round < 3; ++round) {
      for (const auto& [method, ahead] : methods) {
        rows.push_back(R(method, seed, round, 75.0 * (round + 1),
                         -3 + round + ahead + noise * (ahead > 0 ? 1 : -1)));
      }
    }
  }
  return rows;
}

TEST(ExperimentReportTest, TheAblationReportSaysWhichDesignChoiceHelps) {
  const std::vector<Row> rows = EqualTimeRows(
      {{"clrvis", 1.0}, {"clrvis-nomix", -0.5}, {"clrvis-reward", 1.0}, {"drlhp", 0.0}});
  ReportInfo info;
  info.env = "reacher";
  info.mode = ExperimentMode::kAblation;
  info.plan_digest = "0123456789abcdef";
  info.build = "commit 39ec3ae, gcc 12.2.0; Release";
  const std::string report = Report(info, rows, Summarise(rows));
  EXPECT_NE(report.find("from plan `0123456789ab` with commit 39ec3ae, gcc 12.2.0; Release ("),
            std::string::npos)
      << report;  // the build that made it
  EXPECT_NE(report.find("# CLRVis against DRLHP on reacher (ablations, "), std::string::npos);
  EXPECT_NE(report.find("## Statistics: CLRVis against DRLHP at equal human time"),
            std::string::npos);  // H1 as in the short-term report
  const size_t table = report.find("## The paper's design choices");
  ASSERT_NE(table, std::string::npos) << report;
  const std::string rest = report.substr(table);
  const size_t nomix = rest.find("| clrvis | clrvis-nomix | 4 |");
  const size_t reward = rest.find("| clrvis | clrvis-reward | 4 |");
  ASSERT_NE(nomix, std::string::npos) << rest;
  ASSERT_NE(reward, std::string::npos) << rest;
  // the mixed policy helps (1.5 ahead, paired); the contrastive block does not (the same returns)
  const std::string nomix_line = rest.substr(nomix, rest.find('\n', nomix) - nomix);
  EXPECT_EQ(nomix_line.substr(nomix_line.size() - 6), " yes |") << nomix_line;
  const std::string reward_line = rest.substr(reward, rest.find('\n', reward) - reward);
  EXPECT_NE(reward_line.find("0.000 [0.000, 0.000]"), std::string::npos) << reward_line;
  EXPECT_EQ(reward_line.substr(reward_line.size() - 5), " no |") << reward_line;
  EXPECT_EQ(report.find("| clrvis | clrvis-contrastive |"), std::string::npos);  // not run
}

TEST(ExperimentReportTest, WhatMadeAReportIsReadBackFromIt) {
  const std::vector<Row> rows = EqualTimeRows({{"clrvis", 1.0}, {"drlhp", 0.0}});
  ReportInfo info;
  info.env = "reacher";
  info.plan_digest = "0123456789abcdef";
  info.build = "commit 39ec3ae-dirty, gcc 12.2.0; Release, binary 4e8b4708";
  ReportProvenance p = ParseReportProvenance(Report(info, rows, Summarise(rows)));
  EXPECT_EQ(p.plan, "0123456789ab");
  EXPECT_EQ(p.build, info.build);
  info.build.clear();  // a report of no known build: its plan only
  p = ParseReportProvenance(Report(info, rows, Summarise(rows)));
  EXPECT_EQ(p.plan, "0123456789ab");
  EXPECT_EQ(p.build, "");
  // an older report's first paragraph, a cut-off one, one not by Report: nothing named
  for (const std::string text :
       {"Made by `clrvis experiment` (--jobs 2): its jobs ran for 6998 s in all.",
        "Made by `clrvis experiment` from plan `0123456789ab` with commit 39ec3ae",
        "Made by `clrvis experiment` from plan `0123456789ab` with commit 39ec3ae\n (where and "
        "how long each job ran: jobs.csv). ",
        "Made by `clrvis experiment` from plan `0123456789ab` by hand (where and how long each "
        "job ran: jobs.csv). ",
        ""}) {
    p = ParseReportProvenance(text);
    EXPECT_EQ(p.plan + p.build, "") << text;
  }
}

TEST(ExperimentReportTest, TheNoiseReportGivesH1PerNoiseLevel) {
  const std::vector<Row> rows =
      EqualTimeRows({{"clrvis", 1.0}, {"clrvis-n10", 0.6}, {"clrvis-n30", -0.2}, {"drlhp", 0.0}});
  ReportInfo info;
  info.env = "half_cheetah";
  info.mode = ExperimentMode::kNoise;
  const std::string report = Report(info, rows, Summarise(rows));
  const size_t table = report.find("## H1 as the simulated human errs");
  ASSERT_NE(table, std::string::npos) << report;
  const std::string rest = report.substr(table);
  for (const auto& [name, verdict] : std::vector<std::pair<std::string, std::string>>{
           {"clrvis", "yes"}, {"clrvis-n10", "yes"}, {"clrvis-n30", "no"}}) {
    const size_t at = rest.find("| " + name + " | drlhp | 4 |");
    ASSERT_NE(at, std::string::npos) << name << "\n" << rest;
    const std::string line = rest.substr(at, rest.find('\n', at) - at);
    EXPECT_EQ(line.substr(line.size() - verdict.size() - 3), " " + verdict + " |") << line;
  }
  EXPECT_EQ(report.find("## Statistics: CLRVis against DRLHP"), std::string::npos);
}

}  // namespace
}  // namespace clrvis::cli
