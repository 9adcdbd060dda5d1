// `clrvis calibrate`'s reading of the human ranking logs: per-environment mean/median, the
// first rankings of each log skipped on request, a torn last line left out, and a malformed
// line reported with its file and line number.
#include "labeler/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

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
  const RankingTimes& r = times->at("reacher");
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

}  // namespace
}  // namespace clrvis
