// The human-time model's table: a `clrvis human-time` folder read back strictly and its seconds a
// ranking by M and a comparison, env by env.
#include "deploy/experiment/human_time_tables.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "core/build_info.h"
#include "deploy/experiment/job_folder.h"
#include "deploy/experiment/results_tables.h"

namespace clrvis::cli {
namespace {

class HumanTimeTablesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/human_time_tables_" + std::to_string(getpid()) + "/human_time";
    std::system(("rm -rf " + dir_ + " && mkdir -p " + dir_).c_str());
  }
  void TearDown() override {
    if (!HasFailure()) std::system(("rm -rf " + dir_).c_str());
  }
  void Write(const std::string& file, const std::string& text) const {
    std::ofstream(dir_ + "/" + file) << text;
  }
  std::string dir_;
};

constexpr const char* kTable = "env,ranked_clusters,rankings,mean_s,sd_s,median_s,min_s,max_s\n";
constexpr const char* kCompare = "env,rounds,pairs_per_round,mean_s,sd_s,min_s,max_s\n";

TEST_F(HumanTimeTablesTest, SecondsARankingByMAndAComparison) {
  Write("table.csv", std::string(kTable) +
                         "reacher,6,3,161.5,1.3,160.8,160.7,163.0\n"
                         "reacher,12,3,243.8,2.0,243.1,242.3,246.0\n"
                         "swimmer,6,3,164.7,0.2,164.7,164.5,164.9\n");
  Write("compare_table.csv", std::string(kCompare) + "reacher,3,20,5.350,0.000,5.350,5.350\n");
  EXPECT_TRUE(IsHumanTimeFolder(dir_));
  auto h = ReadHumanTimeData(dir_);
  ASSERT_TRUE(h.ok()) << h.status().ToString();
  EXPECT_EQ(h->name, "human_time");
  EXPECT_EQ(ReadHumanTimeData(dir_ + "/")->name, "human_time");  // a folder named with its slash
  EXPECT_EQ(h->ranking.at("reacher").at(12).mean, 243.8);
  EXPECT_EQ(h->ranking.at("reacher").at(12).n, 3);
  const std::string t = HumanTimeTable({*h});
  EXPECT_NE(t.find("| human_time: env | M = 6 | M = 12 | a comparison |"), std::string::npos) << t;
  EXPECT_NE(t.find("| reacher | 161.5 ± 1.3 | 243.8 ± 2.0 | 5.35 ± 0.00 |"), std::string::npos)
      << t;
  EXPECT_NE(t.find("| swimmer | 164.7 ± 0.2 | - | - |"), std::string::npos) << t;
  // first in the README's tables, its folder named
  const std::string all = ResultsTables({}, {*h});
  EXPECT_EQ(all.find("Made by `clrvis tables` from the table.csv, compare_table.csv and "
                     "build.txt of human_time and "),
            0u)
      << all;
  EXPECT_NE(all.find("| (none named) | human_time |"), std::string::npos) << all;
  EXPECT_EQ(HumanTimeTable({}), "");
}

TEST_F(HumanTimeTablesTest, TheBuildThatMadeTheFolderIsReadFromBuildTxt) {
  Write("table.csv", std::string(kTable) + "reacher,6,3,161.5,1.3,160.8,160.7,163.0\n");
  EXPECT_EQ(ReadHumanTimeData(dir_)->build, "");  // none written
  ASSERT_TRUE(WriteHumanTimeBuild(dir_).ok());
  auto h = ReadHumanTimeData(dir_);
  ASSERT_TRUE(h.ok()) << h.status().ToString();
  EXPECT_EQ(h->build, JobBuild::Of(ThisBuild()).ResultsName());  // this build, one line
  EXPECT_NE(ResultsTables({}, {*h}).find("| " + h->build + " | human_time |"), std::string::npos);
  for (const std::string bad : {"", "\n", "commit a\ncommit b\n", "commit a | b\n"}) {
    Write(kHumanTimeBuildFile, bad);
    EXPECT_NE(ReadHumanTimeData(dir_).status().message().find("build.txt: expected one line"),
              std::string::npos)
        << bad;
  }
}

TEST_F(HumanTimeTablesTest, AMalformedTableIsRefusedByLineAndField) {
  const struct {
    std::string file, text, expected;
  } cases[] = {
      {"table.csv", "env,M\nreacher,6\n", "table.csv:1: expected the header"},
      {"table.csv", "reacher,6,3,161.5,1.3,160.8,160.7\n", "table.csv:2: expected 8 fields"},
      {"table.csv", "reacher,six,3,161.5,1.3,160.8,160.7,163\n", "field 'ranked_clusters'"},
      {"table.csv", "reacher,6,3,-1,1.3,160.8,160.7,163\n", "field 'mean_s'"},
      {"table.csv", "../x,6,3,1,1,1,1,1\n", "field 'env'"},
      {"table.csv", "reacher,6,3,1,1,1,1,1\nreacher,6,3,2,1,1,1,1\n",
       "table.csv:3: a second row of reacher at M = 6"},
      {"compare_table.csv", "reacher,3,20,nan,0,5,5\n", "compare_table.csv:2: field 'mean_s'"},
  };
  for (const auto& c : cases) {
    Write("table.csv", std::string(kTable) + "reacher,6,3,161.5,1.3,160.8,160.7,163.0\n");
    Write("compare_table.csv", kCompare);
    Write(c.file, (c.text.rfind("env,M", 0) == 0 ? std::string()
                   : c.file == "table.csv"       ? std::string(kTable)
                                                 : std::string(kCompare)) +
                      c.text);
    const Status s = ReadHumanTimeData(dir_).status();
    EXPECT_NE(s.message().find(c.expected), std::string::npos) << c.text << ": " << s.ToString();
  }
  std::system(("rm -f " + dir_ + "/table.csv").c_str());
  EXPECT_FALSE(IsHumanTimeFolder(dir_));
  EXPECT_FALSE(ReadHumanTimeData(dir_).ok());
}

}  // namespace
}  // namespace clrvis::cli
