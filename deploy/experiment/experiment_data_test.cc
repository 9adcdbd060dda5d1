// An experiment folder read back strictly: results.csv and break_even.csv refused by line and
// field when malformed.
#include "deploy/experiment/experiment_data.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "deploy/experiment/break_even.h"
#include "deploy/experiment/experiment_results.h"

namespace clrvis::cli {
namespace {

class ExperimentDataTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/experiment_data_" + std::to_string(getpid()) + "/reacher";
    std::system(("rm -rf " + dir_ + " && mkdir -p " + dir_).c_str());
  }
  void TearDown() override {
    if (!HasFailure()) std::system(("rm -rf " + dir_).c_str());
  }
  std::string dir_;
};

TEST_F(ExperimentDataTest, AMalformedResultsFileIsRefusedByLineAndField) {
  const struct {
    std::string row, expected;
  } cases[] = {
      {"ppo,reacher,0,0,1,1,1,nan,nan", ":2: field 'method'"},
      {"clrvis,reacher,x,0,1,1,1,nan,nan", ":2: field 'seed'"},
      {"clrvis,reacher,0,0,1,1,1,nan", ":2: expected 9 fields"},
      {"clrvis,reacher,0.5,0,1,1,1,nan,nan", ":2: fields 'seed', 'round'"},
      {"clrvis,reacher,0,0,inf,1,1,nan,nan", ":2: field 'human_seconds'"},
  };
  const std::string header =
      "method,env,seed,round,human_seconds,env_steps,oracle_return,heldout_agreement,"
      "heldout_agreement_top\n";
  for (const auto& c : cases) {
    std::ofstream(dir_ + "/results.csv") << header << c.row << "\n";
    const Status s = ReadExperimentData(dir_).status();
    EXPECT_NE(s.message().find(dir_ + "/results.csv" + c.expected), std::string::npos)
        << c.row << ": " << s.ToString();
  }
  std::ofstream(dir_ + "/results.csv") << "a,b\n";
  EXPECT_NE(ReadExperimentData(dir_).status().message().find(":1: expected the header"),
            std::string::npos);
  EXPECT_FALSE(ReadExperimentData(dir_ + "/none").ok());
}

TEST_F(ExperimentDataTest, AMalformedBreakEvenFileIsRefusedByLineAndField) {
  const std::string& dir = dir_;
  Row row;
  row.method = ExperimentMethod::Clrvis(4);
  ASSERT_TRUE(WriteResults(dir, "reacher", {row}).ok());
  const std::string good = "4,3,-2.0,0.1,150.0,200.0,,100.0,at_most,900.0,above,0.500,0.500";
  const struct {
    std::string row, expected;
  } cases[] = {
      {good, ""},
      {"4,3,-2.0,0.1,150.0,200.0,,100.0,at_most,900.0,above,0.500", ":2: expected 13 fields"},
      {"4.5,3,-2.0,0.1,150.0,200.0,,100.0,at_most,900.0,above,0.5,0.5", "'ranked_clusters'"},
      {"4,3,x,0.1,150.0,200.0,,100.0,at_most,900.0,above,0.5,0.5", "'clrvis_final_mean'"},
      {"4,3,-2.0,0.1,150.0,200.0,below,100.0,,900.0,,0.5,0.5", "'break_even_bound'"},
      {"4,3,-2.0,0.1,150.0,200.0,,100.0,,900.0,,1.5,0.5", "'p_modelled_below'"},
  };
  for (const auto& c : cases) {
    std::ofstream(dir + "/break_even.csv") << kBreakEvenCsvHeader << "\n" << c.row << "\n";
    const Status s = ReadExperimentData(dir).status();
    if (c.expected.empty()) {
      EXPECT_TRUE(s.ok()) << s.ToString();
    } else {
      EXPECT_NE(s.message().find(dir + "/break_even.csv"), std::string::npos) << s.ToString();
      EXPECT_NE(s.message().find(c.expected), std::string::npos) << c.row << ": " << s.ToString();
    }
  }
  std::ofstream(dir + "/break_even.csv") << "ranked_clusters,seeds\n4,3\n";
  EXPECT_NE(ReadExperimentData(dir).status().message().find(":1: expected the header"),
            std::string::npos);
}

}  // namespace
}  // namespace clrvis::cli
