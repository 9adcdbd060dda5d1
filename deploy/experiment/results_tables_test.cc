// The README's tables from the experiments' CSVs: the tables of what the folders hold, and the
// README's block between its markers replaced, nothing else.
#include "deploy/experiment/results_tables.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "deploy/experiment/experiment_results.h"
#include "deploy/experiment/rows_for_tests.h"

namespace clrvis::cli {
namespace {

class ResultsTablesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/tables_" + std::to_string(getpid()) + "/reacher";
    std::system(("rm -rf " + dir_ + " && mkdir -p " + dir_).c_str());
  }
  void TearDown() override {
    if (!HasFailure()) std::system(("rm -rf " + dir_).c_str());
  }
  // 4 seeds of clrvis (ahead by 1), drlhp and the oracle over 3 rounds
  std::vector<Row> Rows() const {
    std::vector<Row> rows;
    for (int seed = 0; seed < 4; ++seed) {
      const double noise = 0.1 * ((seed * 7) % 5 - 2);
      for (int round = kBeforeFeedback; round < 3; ++round) {
        for (const auto& [method, ahead] : {std::pair{ExperimentMethod::Clrvis(), 1.0},
                                            {ExperimentMethod::Drlhp(), 0.0},
                                            {ExperimentMethod::Oracle(), 2.0}}) {
          Row r = ReturnRow(method, seed, round, round < 0 ? 0 : 75.0 * (round + 1),
                            round < 0 ? -4 : -3 + round + ahead + noise * (ahead > 0 ? 1 : -1));
          r.env_steps = 1000.0 * (round + 1);
          rows.push_back(r);
        }
      }
    }
    return rows;
  }
  std::string dir_;
};

TEST_F(ResultsTablesTest, TheTablesOfAnExperimentFolder) {
  const std::vector<Row> rows = Rows();
  ASSERT_TRUE(WriteResults(dir_, "reacher", rows).ok());
  auto data = ReadExperimentData(dir_);
  ASSERT_TRUE(data.ok()) << data.status().ToString();
  EXPECT_EQ(data->name, "reacher");
  EXPECT_EQ(data->env, "reacher");
  ASSERT_EQ(data->rows.size(), rows.size());
  const std::string tables = ResultsTables({*data});
  EXPECT_NE(tables.find("### H1: CLRVis against DRLHP at equal human time"), std::string::npos);
  EXPECT_NE(tables.find("| reacher | 4 | "), std::string::npos) << tables;
  EXPECT_NE(tables.find("| holds / holds |"), std::string::npos) << tables;
  // ahead on each of the 4 seeds: the signed-rank p is the one assignment in 2^4
  EXPECT_NE(tables.find("| 4 of 4 | 0.0625 | holds / holds |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| reacher | DRLHP's best (drlhp) |"), std::string::npos) << tables;
  // CLRVis ahead on every seed: there on every resample of them
  EXPECT_NE(tables.find("x] | 100% |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| reacher | oracle | 4 | - | - | 3000 |"), std::string::npos) << tables;
  // its median and each seed's final return, in the seeds' order
  EXPECT_NE(tables.find("| 0.975 ± 0.085 | 0.95 | 0.8, 1, 1.2, 0.9 |"), std::string::npos)
      << tables;
  EXPECT_EQ(tables.find("### The break-even"), std::string::npos);  // none here
  EXPECT_EQ(ResultsTables({*data}), tables);                        // the same bytes each time
  // a folder with the same runs (linked in) is not repeated in H1 or the speed-ups
  ExperimentData linked = *data;
  linked.name = "linked";
  const std::string both = ResultsTables({*data, linked});
  EXPECT_EQ(both.find("| linked | 4 | "), std::string::npos) << both;
  EXPECT_EQ(both.find("| linked | DRLHP's best"), std::string::npos) << both;
  EXPECT_NE(both.find("| linked | oracle |"), std::string::npos) << both;  // final returns: all
}

TEST_F(ResultsTablesTest, TheTsneProgressionFromMapsCsv) {
  ASSERT_TRUE(WriteResults(dir_, "reacher", Rows()).ok());
  EXPECT_EQ(ResultsTables({*ReadExperimentData(dir_)}).find("t-SNE progression"),
            std::string::npos);  // no maps.csv: no table
  // 4 seeds of 10 rounds: the states' reward rises by 0.1 a round and the gap ratio falls by
  // 0.01 a round, each seed a little off
  std::vector<MapRow> maps;
  auto add = [&maps](const ExperimentMethod& method) {
    for (int seed = 0; seed < 4; ++seed) {
      for (int round = 0; round < 10; ++round) {
        MapRow m;
        m.method = method;
        m.seed = seed;
        m.round = round;
        m.states = 2000;
        m.mean_oracle_reward = -1 + 0.1 * round + 0.01 * seed * (round % 3);
        m.neighbour_gap = 0.01;
        m.gap_ratio = method.ablation == ExperimentMethod::Ablation::kNone
                          ? 0.2 - 0.01 * round + 0.001 * seed * (round % 2)
                          : 0.777;
        maps.push_back(m);
      }
    }
  };
  add(ExperimentMethod::Clrvis());
  ASSERT_TRUE(WriteMaps(dir_, "reacher", maps).ok());
  auto data = ReadExperimentData(dir_);
  ASSERT_TRUE(data.ok()) << data.status().ToString();
  ASSERT_EQ(data->maps.size(), maps.size());
  std::string tables = ResultsTables({*data});
  EXPECT_NE(tables.find("### The t-SNE progression"), std::string::npos) << tables;
  EXPECT_EQ(tables.find("### The maps of CLRVis's variants"), std::string::npos) << tables;
  // rounds 0, 4, 8 and the last (9); round 0 has no change
  EXPECT_NE(tables.find("| reacher | 0 | 4 | -1.000 ± 0.000 | - | - | 0.200 ± 0.000 | - | - |"),
            std::string::npos)
      << tables;
  for (const char* round : {"| reacher | 4 | 4 |", "| reacher | 8 | 4 |", "| reacher | 9 | 4 |"}) {
    EXPECT_NE(tables.find(round), std::string::npos) << round << "\n" << tables;
  }
  EXPECT_EQ(tables.find("| reacher | 5 | 4 |"), std::string::npos);
  const size_t eight = tables.find("| reacher | 8 | 4 | -0.170 ± ");
  EXPECT_NE(eight, std::string::npos) << tables;
  // the change from round 0 at round 8: +0.83 in reward, -0.08 in gap ratio
  const std::string row = tables.substr(eight, tables.find('\n', eight) - eight);
  EXPECT_NE(row.find("| 0.830 ["), std::string::npos) << row;
  EXPECT_NE(row.find("| -0.080 ["), std::string::npos) << row;

  // with an ablation's maps beside full CLRVis's (an ablation folder): no progression (the
  // short-term folder has it) but each variant against full CLRVis at its last round
  add(ExperimentMethod::ClrvisWithout(ExperimentMethod::Ablation::kRewardOnly));
  ASSERT_TRUE(WriteMaps(dir_, "reacher", maps).ok());
  tables = ResultsTables({*ReadExperimentData(dir_)});
  EXPECT_EQ(tables.find("### The t-SNE progression"), std::string::npos) << tables;
  const size_t variant = tables.find("| reacher | clrvis-reward | 9 | 4 | ");
  ASSERT_NE(variant, std::string::npos) << tables;
  const std::string line = tables.substr(variant, tables.find('\n', variant) - variant);
  EXPECT_NE(line.find("| 0.000 [0.000, 0.000] | 0.777 ± 0.000 | 0.66"), std::string::npos) << line;

  // maps.csv of another env than results.csv's is refused
  std::ofstream(dir_ + "/maps.csv")
      << "method,env,seed,round,states,mean_oracle_reward,neighbour_gap,gap_ratio\n"
         "clrvis,swimmer,0,0,60,1,2,0.5\n";
  EXPECT_NE(ReadExperimentData(dir_).status().message().find("maps.csv:2: field 'env'"),
            std::string::npos);
}

TEST_F(ResultsTablesTest, TheMachineTimeFromJobsCsv) {
  ASSERT_TRUE(WriteResults(dir_, "reacher", Rows()).ok());
  EXPECT_EQ(ResultsTables({*ReadExperimentData(dir_)}).find("### Machine time"),
            std::string::npos);  // no jobs.csv: no table
  std::ofstream(dir_ + "/jobs.csv") << "job,method,seed,host,seconds\n"
                                       "clrvis-s0,clrvis,0,vm,150\nclrvis-s1,clrvis,1,vm,170\n"
                                       "clrvis-s2,clrvis,2,other,160\n"
                                       "drlhp-1000-s0,drlhp-1000,0,vm,90\n"
                                       "drlhp-3000-s0,drlhp-3000,0,vm,110\n";
  auto data = ReadExperimentData(dir_);
  ASSERT_TRUE(data.ok()) << data.status().ToString();
  const std::string tables = ResultsTables({*data});
  EXPECT_NE(tables.find("| reacher | 5 | 2 | 680 | 160 | 100 | - |"), std::string::npos) << tables;

  const struct {
    std::string rows, expected;
  } cases[] = {
      {"job,method\n", ":1: expected the header"},
      {"job,method,seed,host,seconds\nclrvis-s0,ppo,0,vm,1\n", ":2: field 'method'"},
      {"job,method,seed,host,seconds\nclrvis-s0,clrvis,0,vm,-1\n", ":2: field 'seconds'"},
      {"job,method,seed,host,seconds\nclrvis-s0,clrvis,0,vm,nan\n", ":2: field 'seconds'"},
      {"job,method,seed,host,seconds\nclrvis-s0,clrvis,0,,1\n", ":2: field 'host'"},
      {"job,method,seed,host,seconds\nclrvis-s0,clrvis,0,vm\n", ":2: expected 5 fields"},
  };
  for (const auto& c : cases) {
    std::ofstream(dir_ + "/jobs.csv") << c.rows;
    const Status s = ReadExperimentData(dir_).status();
    EXPECT_NE(s.message().find(dir_ + "/jobs.csv" + c.expected), std::string::npos)
        << c.rows << ": " << s.ToString();
  }
}

TEST_F(ResultsTablesTest, EachBuildWithTheFoldersItMade) {
  const std::vector<Row> rows = Rows();
  ASSERT_TRUE(WriteResults(dir_, "reacher", rows).ok());
  std::ofstream(dir_ + "/report.md")
      << "# CLRVis against DRLHP on reacher\n\nMade by `clrvis experiment` from plan "
         "`0123456789ab` with commit bc883bdc46a9, gcc 12.2.0; Release (where and how long each "
         "job ran: jobs.csv). Mean oracle episode return.\n";
  auto read = ReadExperimentData(dir_);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(read->made_by.plan, "0123456789ab");
  EXPECT_EQ(read->made_by.build, "commit bc883bdc46a9, gcc 12.2.0; Release");
  std::vector<ExperimentData> folders(4, *read);
  folders[1].name = "half_cheetah";
  folders[2].name = "reacher-heldout";
  folders[2].made_by.build = "commit 9341a67eb737, gcc 12.2.0; Release";
  folders[3].name = "reacher-old";
  folders[3].made_by = {};
  HumanTimeData human_time;
  human_time.name = "human_time";
  const std::string tables = ResultsTables(folders, {human_time});
  EXPECT_NE(
      tables.find("2 builds named; some folders name none.\n\n| build | folders |\n|---|---|\n"
                  "| commit bc883bdc46a9, gcc 12.2.0; Release | reacher, half_cheetah |\n"
                  "| commit 9341a67eb737, gcc 12.2.0; Release | reacher-heldout |\n"
                  "| (none named) | reacher-old, human_time |\n"),
      std::string::npos)
      << tables;
  EXPECT_NE(ResultsTables({*read}).find("1 build named.\n"), std::string::npos);
  std::ofstream(dir_ + "/report.md") << "Made by `clrvis experiment` from plan `0123456789ab` "
                                        "with commit a | b (where and how long each job ran: "
                                        "jobs.csv). ";
  EXPECT_NE(ReadExperimentData(dir_).status().message().find("report.md: the build it names"),
            std::string::npos);  // it would break the table
}

TEST(ResultsPlateauTest, WhetherClrvisStillRisesAtItsLastRounds) {
  // CLRVis over 8 rounds on 4 seeds: rising one a round (each seed a little off), or flat
  auto experiment = [](const std::string& name, double slope) {
    ExperimentData e;
    e.name = name;
    e.env = "reacher";
    for (int seed = 0; seed < 4; ++seed) {
      for (int round = kBeforeFeedback; round < 8; ++round) {
        e.rows.push_back(ReturnRow(ExperimentMethod::Clrvis(), seed, round, 100.0 * (round + 1),
                                   slope * round + 0.1 * ((seed * round) % 3)));
      }
    }
    return e;
  };
  ExperimentData rising = experiment("rising", 1), flat = experiment("flat", 0);
  ExperimentData linked = rising;  // another folder with the same CLRVis runs
  linked.name = "linked";
  const std::string tables = ResultsTables({rising, flat, linked});
  EXPECT_NE(tables.find("### Has CLRVis stopped improving?"), std::string::npos) << tables;
  // rounds 5 and 7 (a quarter of 8 rounds before the last)
  const size_t at = tables.find("| rising | 8 | 4 | A = 5: ");
  ASSERT_NE(at, std::string::npos) << tables;
  const std::string row = tables.substr(at, tables.find('\n', at) - at);
  EXPECT_NE(row.find("B = 7: "), std::string::npos) << row;
  EXPECT_NE(row.find("| still rising |"), std::string::npos) << row;
  EXPECT_NE(tables.find("| flat | 8 | 4 |"), std::string::npos) << tables;
  EXPECT_EQ(tables.find("| linked | 8 |"), std::string::npos) << tables;  // not repeated
}

TEST(ResultsRoundMeansTest, EveryVariantRoundByRound) {
  ExperimentData e;
  e.name = "reacher-noise";
  e.env = "reacher";
  for (const ExperimentMethod& m :
       {ExperimentMethod::Clrvis(), ExperimentMethod::NoisyClrvis(20), ExperimentMethod::Drlhp()}) {
    for (int seed = 0; seed < 2; ++seed) {
      for (int round = kBeforeFeedback; round < 2; ++round) {
        e.rows.push_back(ReturnRow(m, seed, round, round < 0 ? 0 : 161.5 * (round + 1),
                                   round + seed - (m.noise_percent > 0 ? 1 : 0)));
      }
    }
  }
  const std::string tables = ResultsTables({e});
  EXPECT_NE(tables.find("| reacher-noise, by human seconds | 0 | 162 | 323 |"), std::string::npos)
      << tables;
  EXPECT_NE(tables.find("| clrvis | -0.5 ± 0.5 | 0.5 ± 0.5 | 1.5 ± 0.5 |"), std::string::npos)
      << tables;
  EXPECT_NE(tables.find("| clrvis-n20 | -1.5 ± 0.5 | -0.5 ± 0.5 | 0.5 ± 0.5 |"), std::string::npos)
      << tables;
  EXPECT_NE(tables.find("| drlhp | -0.5 ± 0.5 | 0.5 ± 0.5 | 1.5 ± 0.5 |"), std::string::npos)
      << tables;
  // CLRVis alone, or methods at other seconds a round (long-term), have no such table
  std::vector<Row> alone, longer;
  for (Row r : e.rows) {
    if (r.method == ExperimentMethod::Clrvis()) alone.push_back(r);
    if (r.method == ExperimentMethod::Drlhp()) r.human_seconds *= 2;
    longer.push_back(r);
  }
  e.rows = alone;
  EXPECT_EQ(ResultsTables({e}).find("round by round"), std::string::npos);
  e.rows = longer;
  EXPECT_EQ(ResultsTables({e}).find("round by round"), std::string::npos);
}

TEST(ResultsTablesBlockTest, OnlyTheBlockBetweenTheMarkersIsReplaced) {
  const std::string readme =
      "# Results\n\nprose\n\n<!-- clrvis tables: reacher half_cheetah-long -->\nold\n"
      "<!-- /clrvis tables -->\n\nmore prose\n";
  auto folders = TablesFolders(readme);
  ASSERT_TRUE(folders.ok()) << folders.status().ToString();
  EXPECT_EQ(*folders, (std::vector<std::string>{"reacher", "half_cheetah-long"}));
  auto updated = ReplaceTablesBlock(readme, "| new |\n");
  ASSERT_TRUE(updated.ok());
  EXPECT_EQ(*updated,
            "# Results\n\nprose\n\n<!-- clrvis tables: reacher half_cheetah-long -->\n\n| new |\n"
            "\n<!-- /clrvis tables -->\n\nmore prose\n");
  EXPECT_EQ(*ReplaceTablesBlock(*updated, "| new |\n"), *updated);  // idempotent
  EXPECT_FALSE(TablesFolders("no markers").ok());
  EXPECT_FALSE(ReplaceTablesBlock("<!-- /clrvis tables --> <!-- clrvis tables: a -->", "").ok());
  EXPECT_FALSE(TablesFolders("<!-- clrvis tables: ../etc -->\n<!-- /clrvis tables -->").ok());
  EXPECT_FALSE(TablesFolders("<!-- clrvis tables: -->\n<!-- /clrvis tables -->").ok());
}

}  // namespace
}  // namespace clrvis::cli
