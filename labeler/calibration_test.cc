// `clrvis calibrate`'s reading of the human ranking and comparison logs: per-environment
// mean/median, the first records of each log skipped on request, a torn last line left out, a
// malformed line reported with its file and line number, and a skipped pair's seconds charged
// to the usable comparisons.
#include "labeler/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/comparison_log.h"

namespace clrvis {
namespace {

std::string WriteLog(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(CalibrationTest, SummarisesSecondsPerEnvironment) {
  const std::string a =
      WriteLog("cal_a.jsonl",
               R"({"round":0,"env":"reacher","human_seconds":50,"clusters":[[1],[2]]})"
               "\n"
               R"({"round":1,"env":"reacher","human_seconds":30,"clusters":[[1],[2]]})"
               "\n"
               R"({"round":2,"env":"reacher","human_seconds":40,"clusters":[[1],[2]]})"
               "\n"
               R"({"round":0,"env":"swimmer","human_seconds":20,"clusters":[[1],[2]]})"
               "\n"
               R"({"round":1,"env":"swimmer","human_secon)");  // torn by a crash
  const std::string b = WriteLog("cal_b.jsonl", R"({"round":0,"env":"reacher","human_seconds":60})"
                                                "\n\n");
  auto times = CalibrateFromLogs({a, b});
  ASSERT_TRUE(times.ok()) << times.status().ToString();
  ASSERT_EQ(times->size(), 2u);
  const LabelingTimes& r = times->at("reacher");
  EXPECT_EQ(r.seconds, (std::vector<double>{50, 30, 40, 60}));
  EXPECT_DOUBLE_EQ(r.mean, 45);
  EXPECT_DOUBLE_EQ(r.median, 45);
  EXPECT_DOUBLE_EQ(r.min, 30);
  EXPECT_DOUBLE_EQ(r.max, 60);
  EXPECT_NEAR(r.standard_error, std::sqrt(500.0 / 3 / 4), 1e-12);
  EXPECT_EQ(times->at("swimmer").seconds, (std::vector<double>{20}));

  CalibrationOptions skip;
  skip.skip_first = 1;
  auto skipped = CalibrateFromLogs({a, b}, skip);
  ASSERT_TRUE(skipped.ok());
  EXPECT_EQ(skipped->at("reacher").seconds, (std::vector<double>{30, 40}));
  EXPECT_EQ(skipped->at("swimmer").seconds, (std::vector<double>{20}));
}

TEST(CalibrationTest, BadLogsAreErrorsNamingTheLine) {
  const std::string bad = WriteLog("cal_bad.jsonl", R"({"human_seconds":10})"
                                                    "\n"
                                                    R"({"human_seconds":"ten"})"
                                                    "\n");
  auto times = CalibrateFromLogs({bad});
  ASSERT_FALSE(times.ok());
  EXPECT_NE(times.status().message().find("cal_bad.jsonl:2"), std::string::npos)
      << times.status().ToString();
  EXPECT_FALSE(CalibrateFromLogs({WriteLog("cal_nojson.jsonl", "not json\n")}).ok());
  EXPECT_FALSE(CalibrateFromLogs({WriteLog("cal_zero.jsonl", R"({"human_seconds":0})"
                                                             "\n")})
                   .ok());
  EXPECT_FALSE(CalibrateFromLogs({WriteLog("cal_empty.jsonl", "")}).ok());
  EXPECT_FALSE(CalibrateFromLogs({"/nonexistent/log.jsonl"}).ok());
}

// A comparison log as the comparison page writes it (core/comparison_log.h)
std::string WriteComparisons(const std::string& name, const std::string& env,
                             const std::vector<std::pair<PairChoice, double>>& answers) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::remove(path.c_str());
  auto log = std::move(ComparisonLogWriter::Open(path, env)).value();
  for (size_t k = 0; k < answers.size(); ++k) {
    PairAnswer a;
    a.round = 1;
    a.index = static_cast<int>(k);
    a.first = 2 * k;
    a.second = 2 * k + 1;
    a.choice = answers[k].first;
    a.seconds = answers[k].second;
    a.states[a.first] = {0.f};
    a.states[a.second] = {1.f};
    EXPECT_TRUE(log->Append("human-0", a).ok());
  }
  return path;
}

TEST(CalibrationTest, AComparisonsSecondsAreItsAnswersAndASkipsAreChargedToTheRest) {
  const std::string a =
      WriteComparisons("cal_cmp_a.jsonl", "reacher",
                       {{PairChoice::kLeft, 6}, {PairChoice::kSkip, 2}, {PairChoice::kRight, 4}});
  const std::string b = WriteComparisons("cal_cmp_b.jsonl", "half_cheetah",
                                         {{PairChoice::kEqual, 5}, {PairChoice::kLeft, 7}});
  auto times = CalibrateFromComparisonLogs({a, b});
  ASSERT_TRUE(times.ok()) << times.status().ToString();
  ASSERT_EQ(times->size(), 2u);
  const LabelingTimes& r = times->at("reacher");
  EXPECT_EQ(r.seconds, (std::vector<double>{6, 2, 4}));
  EXPECT_DOUBLE_EQ(r.mean, 4);
  EXPECT_DOUBLE_EQ(r.median, 4);
  EXPECT_EQ(r.skipped, 1);
  EXPECT_DOUBLE_EQ(r.per_usable, 6);  // 12 s for 2 usable comparisons
  const LabelingTimes& h = times->at("half_cheetah");
  EXPECT_EQ(h.skipped, 0);
  EXPECT_DOUBLE_EQ(h.per_usable, 6);
  EXPECT_DOUBLE_EQ(h.mean, 6);

  CalibrationOptions skip;
  skip.skip_first = 1;
  auto skipped = CalibrateFromComparisonLogs({a, b}, skip);
  ASSERT_TRUE(skipped.ok());
  EXPECT_EQ(skipped->at("reacher").seconds, (std::vector<double>{2, 4}));
  EXPECT_DOUBLE_EQ(skipped->at("reacher").per_usable, 6);
  EXPECT_EQ(skipped->at("half_cheetah").seconds, (std::vector<double>{7}));

  const std::string all_skips =
      WriteComparisons("cal_cmp_skips.jsonl", "swimmer", {{PairChoice::kSkip, 3}});
  auto none = CalibrateFromComparisonLogs({all_skips});
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->at("swimmer").per_usable, 0) << "no usable comparison: nothing to charge";
  EXPECT_FALSE(CalibrateFromComparisonLogs({WriteLog("cal_cmp_empty.jsonl", "")}).ok());
  // a ranking log is not a comparison log: named by file and line
  const std::string ranking =
      WriteLog("cal_cmp_ranking.jsonl",
               R"({"round":0,"env":"reacher","human_seconds":50,"clusters":[[1],[2]]})"
               "\n");
  const Status wrong = CalibrateFromComparisonLogs({ranking}).status();
  EXPECT_NE(wrong.message().find("cal_cmp_ranking.jsonl:1"), std::string::npos) << wrong.ToString();
}

}  // namespace
}  // namespace clrvis
