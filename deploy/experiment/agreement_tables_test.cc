// The reward models' agreement with the oracle: each seed's mean over its rounds, then over
// seeds; DRLHP's top quarter against CLRVis's, paired; the rounds without a measure, CLRVis's
// variants and a folder's runs shown before left out.
#include "deploy/experiment/agreement_tables.h"

#include <gtest/gtest.h>

#include "deploy/experiment/rows_for_tests.h"

namespace clrvis::cli {
namespace {

// 3 seeds of CLRVis (top quarter 0.4 + seed / 100), DRLHP (0.6 + seed / 100), CLRVis at M = 8
// (as CLRVis) and a noise level over rounds 0-2; round 0 has no measure (a first reward model has
// nothing to be measured on), round 2 of CLRVis all pairs 0.9, round 1 0.8
ExperimentData Folder() {
  ExperimentData e;
  e.name = "reacher";
  e.env = "reacher";
  for (int seed = 0; seed < 3; ++seed) {
    for (int round = 0; round < 3; ++round) {
      for (const auto& m : {ExperimentMethod::Clrvis(), ExperimentMethod::Drlhp(),
                            ExperimentMethod::NoisyClrvis(10), ExperimentMethod::Oracle(),
                            ExperimentMethod::Clrvis(8)}) {
        Row r = ReturnRow(m, seed, round, 100.0 * (round + 1), -1);
        if (round > 0 && m.takes_feedback()) {
          const bool drlhp = m.kind == ExperimentMethod::Kind::kDrlhp;
          r.heldout_agreement = drlhp ? 0.75 : 0.7 + 0.1 * round;
          r.heldout_agreement_top = (drlhp ? 0.6 : 0.4) + seed / 100.0;
        }
        e.rows.push_back(r);
      }
    }
  }
  return e;
}

TEST(AgreementTablesTest, EachSeedsMeanOverItsRoundsThenOverSeeds) {
  const std::vector<Agreement> a = AgreementsOf(Folder());
  ASSERT_EQ(a.size(), 3u);  // CLRVis, CLRVis at M = 8 and DRLHP: no noise level, no oracle
  EXPECT_EQ(a[0].method, ExperimentMethod::Clrvis());
  EXPECT_EQ(a[1].method, ExperimentMethod::Clrvis(8));
  EXPECT_EQ(a[0].seeds, (std::vector<int>{0, 1, 2}));
  EXPECT_NEAR(a[0].all[1], 0.85, 1e-12);  // rounds 1 and 2
  EXPECT_NEAR(a[0].top[2], 0.42, 1e-12);
  const std::string t = AgreementTable({Folder()});
  EXPECT_NE(t.find("| reacher | clrvis | 3 | 0.850 ± 0.000 | 0.410 ± 0.006 | - |"),
            std::string::npos)
      << t;
  // DRLHP's top quarter 0.2 above CLRVis's on every seed
  EXPECT_NE(
      t.find("| reacher | drlhp | 3 | 0.750 ± 0.000 | 0.610 ± 0.006 | 0.200 [0.200, 0.200] |"),
      std::string::npos)
      << t;
  EXPECT_NE(
      t.find("| reacher | clrvis-m8 | 3 | 0.850 ± 0.000 | 0.410 ± 0.006 | 0.000 [0.000, 0.000] |"),
      std::string::npos)
      << t;
  EXPECT_EQ(t.find("clrvis-n10"), std::string::npos);
}

TEST(AgreementTablesTest, AFolderOfTheSameRunsIsNotRepeatedAndOneWithoutAMeasureGivesNone) {
  ExperimentData again = Folder();
  again.name = "reacher-modelled";
  const std::string t = AgreementTable({Folder(), again});
  EXPECT_EQ(t.find("| reacher-modelled |"), std::string::npos) << t;
  ExperimentData none = Folder();
  for (Row& r : none.rows) r.heldout_agreement = r.heldout_agreement_top = NAN;
  EXPECT_EQ(AgreementTable({none}), "");
}

}  // namespace
}  // namespace clrvis::cli
