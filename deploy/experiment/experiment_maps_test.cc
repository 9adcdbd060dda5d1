// The maps as numbers: every finished CLRVis job's maps by round (a malformed map left out, the
// other methods' jobs and unfinished ones skipped), maps.csv written and read back with every
// field checked, and the report's table of one method.
#include "deploy/experiment/experiment_maps.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace clrvis::cli {
namespace {

class ExperimentMapsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/maps_" + std::to_string(getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + dir_ + " && mkdir -p " + dir_).c_str());
  }
  // a job with two rounds, finished unless told otherwise
  JobSpec Job(const std::string& name, ExperimentMethod method, int seed, bool finished = true) {
    JobSpec j;
    j.name = name;
    j.method = method;
    j.seed = seed;
    j.rounds = 2;
    j.dir = dir_ + "/jobs/" + name;
    std::system(("mkdir -p " + j.run_dir() + "/maps").c_str());
    if (finished) std::ofstream(j.dir + "/DONE") << "{}\n";
    return j;
  }
  // 60 states on a line: by reward (ordered), or alternating low and high
  static void WriteMap(const JobSpec& job, int round, bool ordered) {
    std::ofstream map(job.run_dir() + "/maps/round_00" + std::to_string(round) + ".csv");
    map << "state_id,x,y,oracle_reward,learned_reward\n";
    for (int i = 0; i < 60; ++i) {
      const double reward = ordered ? i : (i % 2 ? 30 + i / 2 : i / 2);
      map << i << "," << i << ",0," << reward << ",nan\n";
    }
  }
  std::string dir_;
};

TEST_F(ExperimentMapsTest, EveryFinishedClrvisJobsMapsByRound) {
  const JobSpec a = Job("clrvis-s0", ExperimentMethod::Clrvis(), 0);
  const JobSpec b = Job("clrvis-s1", ExperimentMethod::Clrvis(), 1);
  const JobSpec nomix =
      Job("clrvis-nomix-s0",
          ExperimentMethod::ClrvisWithout(ExperimentMethod::Ablation::kNoMixedPolicy), 0);
  const JobSpec unfinished = Job("clrvis-s2", ExperimentMethod::Clrvis(), 2, /*finished=*/false);
  const JobSpec drlhp = Job("drlhp-s0", ExperimentMethod::Drlhp(), 0);
  WriteMap(a, 0, true);
  WriteMap(b, 0, false);
  WriteMap(b, 1, true);
  WriteMap(nomix, 0, false);
  WriteMap(unfinished, 0, true);
  WriteMap(drlhp, 0, true);  // not CLRVis's: not read
  std::ofstream(a.run_dir() + "/maps/round_001.csv") << "state_id,x,y,oracle_reward\n1,2,x,4\n";

  const std::vector<MapRow> rows = ReadMapRows({a, drlhp, b, nomix, unfinished});
  ASSERT_EQ(rows.size(), 4u);  // a's round 1 is malformed
  EXPECT_EQ(rows[0].method.Name(), "clrvis");
  EXPECT_EQ(rows[0].seed, 0);
  EXPECT_EQ(rows[0].round, 0);
  EXPECT_EQ(rows[0].states, 60);
  EXPECT_DOUBLE_EQ(rows[0].mean_oracle_reward, 29.5);
  EXPECT_LT(rows[0].gap_ratio, 0.25);
  EXPECT_GT(rows[1].gap_ratio, 0.5);  // b's round 0: neighbours far apart in reward
  EXPECT_EQ(rows[2].round, 1);
  EXPECT_EQ(rows[3].method.Name(), "clrvis-nomix");

  // the report's table: CLRVis's own maps only, not the ablation's
  const auto gaps = MapGapsOf(rows, ExperimentMethod::Clrvis(), 0);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps.at(0).seeds, 2);
  EXPECT_DOUBLE_EQ(gaps.at(0).first_seed_ratio, rows[0].gap_ratio);
  EXPECT_DOUBLE_EQ(gaps.at(0).ratio, (rows[0].gap_ratio + rows[1].gap_ratio) / 2);
  EXPECT_EQ(gaps.at(1).seeds, 1);
  EXPECT_TRUE(std::isnan(gaps.at(1).first_seed_ratio));  // seed 0 has no round 1
}

TEST_F(ExperimentMapsTest, MapsCsvReadsBackAsWritten) {
  const JobSpec a = Job("clrvis-s0", ExperimentMethod::Clrvis(), 0);
  WriteMap(a, 0, true);
  WriteMap(a, 1, false);
  const std::vector<MapRow> rows = ReadMapRows({a});
  ASSERT_TRUE(WriteMaps(dir_, "reacher", rows).ok());
  auto back = ReadMapsCsv(dir_, "reacher");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ((*back)[k].method, rows[k].method);
    EXPECT_EQ((*back)[k].round, rows[k].round);
    EXPECT_EQ((*back)[k].states, 60);
    EXPECT_NEAR((*back)[k].gap_ratio, rows[k].gap_ratio, 1e-5 * rows[k].gap_ratio);
  }
  // a folder from before maps.csv: no rows, no error
  auto none = ReadMapsCsv(dir_ + "/jobs", "reacher");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST_F(ExperimentMapsTest, AMalformedMapsCsvNamesTheLineAndField) {
  const std::string header =
      "method,env,seed,round,states,mean_oracle_reward,neighbour_gap,gap_ratio\n";
  auto refused = [this](const std::string& text) {
    std::ofstream(dir_ + "/maps.csv") << text;
    auto r = ReadMapsCsv(dir_, "reacher");
    return r.ok() ? std::string("accepted") : r.status().message();
  };
  EXPECT_NE(refused("method,seed\n").find("maps.csv:1: expected the header"), std::string::npos);
  EXPECT_NE(refused(header + "clrvis,reacher,0,0,60,1,2\n").find(":2: expected 8 fields"),
            std::string::npos);
  EXPECT_NE(refused(header + "drlhp,reacher,0,0,60,1,2,0.5\n").find("field 'method'"),
            std::string::npos);
  EXPECT_NE(refused(header + "bogus,reacher,0,0,60,1,2,0.5\n").find("field 'method'"),
            std::string::npos);
  EXPECT_NE(refused(header + "clrvis,reacher,0,0,60,1,2,0.5\nclrvis,swimmer,1,0,60,1,2,0.5\n")
                .find(":3: field 'env'"),
            std::string::npos);
  EXPECT_NE(refused(header + "clrvis,reacher,0,0.5,60,1,2,0.5\n").find("field 'round'"),
            std::string::npos);
  EXPECT_NE(refused(header + "clrvis,reacher,0,0,60,1,2,nan\n").find("field 'gap_ratio'"),
            std::string::npos);
  EXPECT_NE(refused(header + "clrvis,reacher,-1,0,60,1,2,0.5\n").find("field 'seed'"),
            std::string::npos);
  EXPECT_EQ(refused(header + "clrvis-nomix,reacher,3,7,60,-0.01,0.002,0.08\n"), "accepted");
}

}  // namespace
}  // namespace clrvis::cli
