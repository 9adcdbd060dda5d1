// The break-even sweeps' tables: DRLHP's final return at each budget, and the choice of M by
// the rule of docs/experiment.md over the folders of the same seeds.
#include "deploy/experiment/break_even_tables.h"

#include <gtest/gtest.h>

#include "deploy/experiment/break_even.h"
#include "deploy/experiment/rows_for_tests.h"

namespace clrvis::cli {
namespace {

// a break-even folder's data: CLRVis at M = 4, 6, 8 and DRLHP at B = 10, 100 on `seeds`, and
// P(modelled < break-even) of each M as given
ExperimentData Sweep(const std::string& name, std::vector<int> seeds,
                     const std::vector<std::pair<int, double>>& p) {
  ExperimentData e;
  e.name = name;
  e.env = "reacher";
  for (int seed : seeds) {
    for (int round = 0; round < 2; ++round) {
      for (const ExperimentMethod& m :
           {ExperimentMethod::Clrvis(4), ExperimentMethod::Clrvis(6), ExperimentMethod::Clrvis(8),
            ExperimentMethod::DrlhpPerRound(10), ExperimentMethod::DrlhpPerRound(100)}) {
        e.rows.push_back(ReturnRow(
            m, seed, round, (round + 1) * (m.drlhp_per_round > 0 ? 3.0 * m.drlhp_per_round : 150.0),
            -m.drlhp_per_round / 10.0 - m.ranked_clusters - seed - round));
      }
    }
  }
  std::vector<std::string> header;
  for (const char* c = kBreakEvenCsvHeader; *c;) {
    const char* comma = c;
    while (*comma && *comma != ',') ++comma;
    header.emplace_back(c, comma);
    c = *comma ? comma + 1 : comma;
  }
  e.break_even.push_back(header);
  for (const auto& [m, pm] : p) {
    char p_text[16];
    std::snprintf(p_text, sizeof(p_text), "%.3f", pm);
    e.break_even.push_back({std::to_string(m), std::to_string(seeds.size()), "-2.0", "0.1", "150.0",
                            "200.0", "", "100.0", "at_most", "900.0", "above", p_text, "0.5"});
  }
  return e;
}

TEST(BreakEvenTablesTest, TheRuleSumsOverTheFoldersOfTheSameSeeds) {
  const std::string t = MRuleTable({
      Sweep("reacher-heldout", {100, 101, 102}, {{4, 0.2}, {6, 0.9}, {8, 0.5}}),
      Sweep("cheetah-heldout", {100, 101, 102}, {{4, 0.3}, {6, 0.5}, {8, 0.9}}),
      Sweep("reacher-reported", {0, 1, 2, 3}, {{4, 1.0}, {6, 0.1}, {8, 0.2}}),
  });
  // seeds 100-102: 6 and 8 tie at 1.4, the smaller wins; the reported seeds choose alone
  EXPECT_NE(t.find("| seeds 100-102: M | reacher-heldout | cheetah-heldout | sum | |"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| 6 | 0.900 | 0.500 | 1.400 | **chosen** |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 8 | 0.500 | 0.900 | 1.400 |  |"), std::string::npos) << t;
  EXPECT_NE(t.find("| seeds 0-3: M | reacher-reported | sum | |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 4 | 1.000 | 1.000 | **chosen** |"), std::string::npos) << t;
  // an M one folder did not sweep is no candidate, however large its P in the other
  const std::string partial = MRuleTable({
      Sweep("a", {0, 1}, {{4, 0.1}, {6, 0.2}}),
      Sweep("b", {0, 1}, {{4, 0.1}, {8, 1.0}}),
  });
  EXPECT_NE(partial.find("| 4 | 0.100 | 0.100 | 0.200 | **chosen** |"), std::string::npos)
      << partial;
  EXPECT_NE(partial.find("| 8 | - | 1.000 | - |  |"), std::string::npos) << partial;
  EXPECT_EQ(MRuleTable({}), "");
}

TEST(BreakEvenTablesTest, DrlhpsFinalReturnAtEachBudget) {
  const ExperimentData e = Sweep("reacher-break-even", {0, 1}, {{4, 0.5}});
  const std::string t = DrlhpBudgetsTable({e, e});  // the same runs linked in: shown once
  // B = 10: -1 - seed - round at round 1 over seeds 0, 1: -2.5 ± 0.5; 30 s a round
  EXPECT_NE(t.find("| experiment | 10 (30) | 100 (300) |"), std::string::npos) << t;
  EXPECT_NE(t.find("| reacher-break-even | -2.5 ± 0.5 | -11.5 ± 0.5 |"), std::string::npos) << t;
  EXPECT_EQ(t.find("| reacher-break-even |", t.find("| reacher-break-even |") + 1),
            std::string::npos)
      << t;
  const std::string none = DrlhpBudgetsTable({});
  EXPECT_EQ(none, "");
}

}  // namespace
}  // namespace clrvis::cli
