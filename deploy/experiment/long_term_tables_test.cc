// H2 from a long-term folder: each DRLHP budget's last return against CLRVis's, paired by seed.
#include "deploy/experiment/long_term_tables.h"

#include <gtest/gtest.h>

#include "deploy/experiment/rows_for_tests.h"

namespace clrvis::cli {
namespace {

// CLRVis over 3 rounds and DRLHP-1000 and -10000 over 2 (their last round later in human time),
// on 4 seeds: DRLHP-1000 ends level with CLRVis, DRLHP-10000 1 above
ExperimentData LongTerm() {
  ExperimentData e;
  e.name = "reacher-long";
  e.env = "reacher";
  for (int seed = 0; seed < 4; ++seed) {
    const double noise = 0.1 * ((seed * 7) % 5 - 2);
    auto add = [&](const ExperimentMethod& m, int round, double seconds, double value) {
      e.rows.push_back(ReturnRow(m, seed, round, seconds, value));
    };
    for (int round = kBeforeFeedback; round < 3; ++round) {
      add(ExperimentMethod::Clrvis(), round, 100.0 * (round + 1), -3 + round + noise);
    }
    for (int round = kBeforeFeedback; round < 2; ++round) {
      add(ExperimentMethod::Drlhp(1000), round, 1500.0 * (round + 1), -2 + round - noise);
      add(ExperimentMethod::Drlhp(10000), round, 15000.0 * (round + 1),
          -1 + round + (seed % 2 ? 0.2 : -0.2));
    }
    add(ExperimentMethod::Oracle(), 0, 0, 0);
  }
  return e;
}

TEST(LongTermTablesTest, EachDrlhpBudgetAgainstClrvisAtTheirLastRounds) {
  const ExperimentData e = LongTerm();
  const std::string t = H2Table({e, e});  // a folder linked in again: shown once
  EXPECT_NE(t.find("### H2"), std::string::npos) << t;
  // CLRVis ends at -1 + noise after 300 s, DRLHP-1000 at -1 - noise after 3000 s: paired -2 *
  // noise, level on average; DRLHP-10000 at 0 +- 0.2 after 30000 s: 1 above
  EXPECT_NE(t.find("| reacher-long | drlhp-1000 | 4 | 3000 | -1.025 ± 0.085 (300 s) | "
                   "-0.975 ± 0.085 | 0.050 [-0.250, 0.300] | "),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| indistinguishable |"), std::string::npos) << t;
  EXPECT_NE(t.find("| reacher-long | drlhp-10000 | 4 | 30000 | "), std::string::npos) << t;
  EXPECT_NE(t.find("| DRLHP better |"), std::string::npos) << t;
  EXPECT_EQ(t.find("| reacher-long |", t.rfind("drlhp-10000") + 1), std::string::npos) << t;
  EXPECT_EQ(t.find("oracle"), std::string::npos) << t;
  // no DRLHP budget, or no full CLRVis: no table
  ExperimentData short_term = e;
  short_term.rows.clear();
  for (const Row& r : e.rows) {
    if (r.method.drlhp_total == 0) short_term.rows.push_back(r);
  }
  EXPECT_EQ(H2Table({short_term}), "");
  EXPECT_EQ(H2Table({}), "");
}

}  // namespace
}  // namespace clrvis::cli
