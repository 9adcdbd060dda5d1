// The paper's claims measured: each verdict by its rule, from the folders that test it.
#include "deploy/experiment/claims_table.h"

#include <gtest/gtest.h>

#include <tuple>

#include "deploy/experiment/rows_for_tests.h"

namespace clrvis::cli {
namespace {

// `env`'s short-term folder: 4 seeds of CLRVis `ahead` of DRLHP (each seed's noise, half of it on
// DRLHP's side) over
// 3 rounds, and maps of CLRVis over 6 rounds whose reward rises by `rise` a round and whose gap
// ratio falls by `fall` (a seed's own noise on top)
ExperimentData ShortTerm(const std::string& env, double ahead, double rise, double fall) {
  ExperimentData e;
  e.name = e.env = env;
  for (int seed = 0; seed < 4; ++seed) {
    const double noise = 0.1 * ((seed * 7) % 5 - 2);
    for (int round = kBeforeFeedback; round < 3; ++round) {
      for (const auto& [method, lead, spread] : {std::tuple{ExperimentMethod::Clrvis(), ahead, 1.0},
                                                 {ExperimentMethod::Drlhp(), 0.0, 0.5}}) {
        e.rows.push_back(ReturnRow(method, seed, round, round < 0 ? 0 : 75.0 * (round + 1),
                                   round < 0 ? -4 : -3 + round + lead + spread * noise));
      }
    }
    for (int round = 0; round < 6; ++round) {
      MapRow m;
      m.method = ExperimentMethod::Clrvis();
      m.seed = seed;
      m.round = round;
      m.states = 100;
      m.mean_oracle_reward = -1 + rise * round + 0.01 * noise * round;
      m.gap_ratio = 0.3 - fall * round + 0.001 * noise * round;
      e.maps.push_back(m);
    }
  }
  return e;
}

TEST(ClaimsTableTest, EachClaimByItsRule) {
  const std::string t = ClaimsTable({
      ShortTerm("reacher", 1.0, 0.05, 0.01),        // H1 holds; the maps progress
      ShortTerm("swimmer", 1.0, 0.0, 0.0),          // CLRVis ahead where the paper found them even
      ShortTerm("half_cheetah", 0.0, 0.05, -0.01),  // even; the reward rises, the gap grows
  });
  EXPECT_NE(t.find("| H1 on reacher: "), std::string::npos) << t;
  EXPECT_NE(t.find("reacher: CLRVis better at 95%; CLRVis - DRLHP over the grid 0.988 ["),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("CLRVis ends ahead on 4 of 4 seeds | reproduced |"), std::string::npos) << t;
  EXPECT_NE(t.find("| even | swimmer: CLRVis better at 95%;"), std::string::npos) << t;
  EXPECT_NE(t.find("ahead on 4 of 4 seeds | not reproduced |"), std::string::npos) << t;
  EXPECT_NE(t.find("| CLRVis better | half_cheetah: even;"), std::string::npos) << t;
  // the t-SNE progression: both (reacher), the reward alone (half_cheetah), neither (swimmer)
  EXPECT_NE(t.find("reacher: the states' mean oracle reward 0.199 ["), std::string::npos) << t;
  EXPECT_NE(t.find("by round 5 | reproduced |"), std::string::npos) << t;
  EXPECT_NE(t.find("half_cheetah: the states' mean oracle reward 0.199"), std::string::npos) << t;
  EXPECT_NE(t.find("| partly |"), std::string::npos) << t;
  EXPECT_EQ(t.find("H2"), std::string::npos) << t;  // no long-term folder
  // the same comparison with both methods charged by the human-time model: a row of its own
  ExperimentData modelled = ShortTerm("reacher", 1.0, 0.05, 0.01);
  modelled.name = "reacher-modelled";
  const std::string both = ClaimsTable({modelled});
  EXPECT_NE(both.find("| H1 on reacher, both methods charged by the human-time model: "),
            std::string::npos)
      << both;
  EXPECT_NE(both.find("| reacher-modelled: CLRVis better at 95%;"), std::string::npos) << both;
  // DRLHP ahead on every seed: the other way round at 95%
  const std::string behind = ClaimsTable({ShortTerm("reacher", -1.0, 0.05, 0.01)});
  EXPECT_NE(behind.find("| reacher: DRLHP better at 95%;"), std::string::npos) << behind;
  EXPECT_NE(behind.find("ahead on 0 of 4 seeds | not reproduced |"), std::string::npos) << behind;
  // an env the paper did not run, or a folder that is not the short-term one: no claim
  ExperimentData other = ShortTerm("ant", 1.0, 0.05, 0.01);
  EXPECT_EQ(ClaimsTable({other}), "");
  other = ShortTerm("reacher", 1.0, 0.05, 0.01);
  other.name = "reacher-ablation";
  EXPECT_EQ(ClaimsTable({other}), "");
}

// a long-term folder: CLRVis over 3 rounds (100 s each), DRLHP-1000 and -10000 over 2 rounds on
// their own schedules; DRLHP-10000 at -1 + `drlhp_lead` from its first round, CLRVis ending at
// -1
ExperimentData LongTerm(double drlhp_lead) {
  ExperimentData e;
  e.name = "half_cheetah-long";
  e.env = "half_cheetah";
  for (int seed = 0; seed < 4; ++seed) {
    const double noise = 0.1 * ((seed * 7) % 5 - 2);
    auto add = [&](const ExperimentMethod& m, int round, double seconds, double value) {
      e.rows.push_back(ReturnRow(m, seed, round, seconds, value));
    };
    for (int round = kBeforeFeedback; round < 3; ++round) {
      add(ExperimentMethod::Clrvis(), round, round < 0 ? 0 : 100.0 * (round + 1),
          round < 0 ? -4 : -3 + round + noise);
    }
    for (int round = kBeforeFeedback; round < 2; ++round) {
      add(ExperimentMethod::Drlhp(1000), round, round < 0 ? 0 : 1500.0 * (round + 1), -4 + round);
      add(ExperimentMethod::Drlhp(10000), round, round < 0 ? 0 : 15000.0 * (round + 1),
          round < 0 ? -4 : -1 + drlhp_lead + 0.05 * (seed % 2 ? 1 : -1));
    }
  }
  return e;
}

TEST(ClaimsTableTest, H2AndTheSpeedUpFromALongTermFolder) {
  // DRLHP-10000 ends 1 below CLRVis (H2 fails), which reaches it after its second round
  std::string t = ClaimsTable({LongTerm(-1.0)});
  EXPECT_NE(t.find("| H2 on half_cheetah: "), std::string::npos) << t;
  EXPECT_NE(t.find("drlhp-10000 (30000 s) against CLRVis (300 s): DRLHP worse at 95%"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| not reproduced |\n| The speed-up"), std::string::npos) << t;
  // DRLHP's best, -2 at 15000 s, is CLRVis's in its first round, after 100 s on the mean (300 s
  // on some resamples): faster at 95%, by more than the paper's 7x
  EXPECT_NE(t.find("| 7x (12489 s against 1800 s) | half_cheetah-long: 50.00x [50.00x, 75.00x] "
                   "over seeds; CLRVis gets there in 100% of the resamples | partly (faster at "
                   "95%, by another factor) |"),
            std::string::npos)
      << t;
  // DRLHP-10000 above CLRVis: H2 holds; CLRVis never gets to DRLHP's best
  t = ClaimsTable({LongTerm(0.5)});
  EXPECT_NE(t.find("DRLHP better at 95%"), std::string::npos) << t;
  EXPECT_NE(t.find("CLRVis never gets there, 0x"), std::string::npos) << t;
  EXPECT_NE(t.find("0% of the resamples | not reproduced |\n"), std::string::npos) << t;
}

}  // namespace
}  // namespace clrvis::cli
