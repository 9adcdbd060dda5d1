// What an experiment collects from its jobs: rows from a run's metrics.csv and the oracle's
// curve.csv (thinned), a malformed file left out, and the tidy results, summary and figure
// inputs it writes.
#include "deploy/experiment/experiment_results.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace clrvis::cli {
namespace {

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ExperimentResultsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/results_" + std::to_string(getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + dir_ + " && mkdir -p " + dir_).c_str());
  }
  JobSpec Job(const std::string& name, ExperimentMethod method, int seed) {
    JobSpec j;
    j.name = name;
    j.method = method;
    j.seed = seed;
    j.dir = dir_ + "/jobs/" + name;
    std::system(("mkdir -p " + j.run_dir()).c_str());
    return j;
  }
  std::string dir_;
};

TEST_F(ExperimentResultsTest, RowsFromRunsAndTheOracle) {
  const JobSpec clrvis = Job("clrvis-s1", ExperimentMethod::Clrvis(), 1);
  std::ofstream(clrvis.run_dir() + "/metrics.csv")
      << "round,human_seconds,env_steps,oracle_return,episodes,wall_s,rankings,comparison_sets,"
         "states,agreement,agreement_top,heldout_agreement,heldout_agreement_top\n"
      << "0,75.000,1000,-3.5,20,10,1,0,2000,0.9,0.6,nan,nan\n"
      << "1,150.000,2000,-2.5,20,20,2,0,4000,0.9,0.6,0.8,0.55\n";
  std::vector<Row> rows = ReadJobRows(clrvis);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].method, ExperimentMethod::Clrvis());
  EXPECT_EQ(rows[1].seed, 1);
  EXPECT_EQ(rows[1].round, 1);
  EXPECT_EQ(rows[1].human_seconds, 150);
  EXPECT_EQ(rows[1].env_steps, 2000);
  EXPECT_EQ(rows[1].oracle_return, -2.5);
  EXPECT_DOUBLE_EQ(rows[1].heldout_agreement, 0.8);
  EXPECT_TRUE(std::isnan(rows[0].heldout_agreement));
  EXPECT_EQ(CsvRows(clrvis.run_dir() + "/metrics.csv"), 2u);
  // with its curve.csv, the x = 0 point first: the first rollout's return, at 0 s and 0 steps
  std::ofstream(clrvis.run_dir() + "/curve.csv")
      << "update,env_steps,round,episodes,oracle_return,learned_return\n"
      << "1,512,0,10,-9.25,3\n2,1024,0,10,-8,4\n";
  rows = ReadJobRows(clrvis);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].round, kBeforeFeedback);
  EXPECT_EQ(rows[0].human_seconds, 0);
  EXPECT_EQ(rows[0].env_steps, 0);
  EXPECT_EQ(rows[0].oracle_return, -9.25);
  EXPECT_EQ(rows[0].seed, 1);
  EXPECT_EQ(rows[1].round, 0);
  EXPECT_EQ(CsvRows(clrvis.run_dir() + "/metrics.csv"), 2u);  // rounds done: still 2

  const JobSpec oracle = Job("oracle-s0", ExperimentMethod::Oracle(), 0);
  std::ofstream curve(oracle.run_dir() + "/curve.csv");
  curve << "update,env_steps,round,episodes,oracle_return,learned_return\n";
  for (int u = 1; u <= 1000; ++u) curve << u << "," << u * 512 << ",0,10," << -u << ",0\n";
  curve.close();
  rows = ReadJobRows(oracle);
  ASSERT_EQ(rows.size(), 200u);  // every fifth update, the last one among them
  EXPECT_EQ(rows.back().env_steps, 1000 * 512);
  EXPECT_EQ(rows.back().oracle_return, -1000);

  const JobSpec broken = Job("drlhp-s0", ExperimentMethod::Drlhp(), 0);
  std::ofstream(broken.run_dir() + "/metrics.csv") << "round,human_seconds\n0,lots\n";
  EXPECT_TRUE(ReadJobRows(broken).empty());
  EXPECT_TRUE(ReadJobRows(Job("none", ExperimentMethod::Drlhp(), 0)).empty());
}

TEST_F(ExperimentResultsTest, TheFilesItWrites) {
  std::vector<Row> rows;
  for (int seed = 0; seed < 2; ++seed) {
    Row r;
    r.method = ExperimentMethod::Drlhp(3000);
    r.seed = seed;
    r.human_seconds = 750;
    r.env_steps = 1000;
    r.oracle_return = -2 - seed;
    rows.push_back(r);
    r.method = ExperimentMethod::Oracle();
    r.human_seconds = 0;
    r.oracle_return = -1;
    rows.push_back(r);
  }
  ASSERT_TRUE(WriteResults(dir_, "reacher", rows).ok());
  const Summary summary = Summarise(rows);
  ASSERT_TRUE(WriteSummary(dir_, summary).ok());
  ASSERT_TRUE(WriteFigureInputs(dir_, rows, summary, /*from_zero=*/false).ok());
  const std::string results = Read(dir_ + "/results.csv");
  EXPECT_EQ(results.rfind("method,env,seed,round,human_seconds,", 0), 0u) << results;
  EXPECT_NE(results.find("drlhp-3000,reacher,1,0,750.000,1000,-3,"), std::string::npos) << results;
  const std::string s = Read(dir_ + "/summary.csv");
  EXPECT_NE(s.find("drlhp-3000,0,750.000,1000,-2.5,0.5,2\n"), std::string::npos) << s;
  EXPECT_EQ(Read(dir_ + "/methods.txt"), "drlhp-3000\n");
  EXPECT_EQ(Read(dir_ + "/oracle_line.csv"), "750,-1\n750,-1\n");
  ASSERT_TRUE(WriteFigureInputs(dir_, rows, summary, /*from_zero=*/true).ok());
  EXPECT_EQ(Read(dir_ + "/oracle_line.csv"), "0,-1\n750,-1\n");  // the short-term figure
  // every run's curve, a blank line after each: the figures' thin lines
  const std::string seeds = Read(dir_ + "/seeds.csv");
  EXPECT_EQ(seeds.rfind("# method,seed,round,human_seconds,env_steps,oracle_return\n", 0), 0u);
  EXPECT_NE(seeds.find("drlhp-3000,1,0,750.000,1000,-3\n\n"), std::string::npos) << seeds;
  EXPECT_NE(seeds.find("oracle,"), std::string::npos) << seeds;
}

}  // namespace
}  // namespace clrvis::cli
