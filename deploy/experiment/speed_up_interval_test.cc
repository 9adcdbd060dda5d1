// The speed-up's bootstrap over seeds: a speed-up every seed shares has a point interval; one
// that rests on a few seeds has a wide one, and the resamples without them count CLRVis as
// never reaching DRLHP's best.
#include "deploy/experiment/speed_up_interval.h"

#include <gtest/gtest.h>

#include "deploy/experiment/rows_for_tests.h"

namespace clrvis::cli {
namespace {

// CLRVis and DRLHP over 4 rounds of 100 s; `clrvis` and `drlhp` give a seed's return per round
template <typename C, typename D>
std::vector<Row> Rows(int seeds, C clrvis, D drlhp) {
  std::vector<Row> rows;
  for (int seed = 0; seed < seeds; ++seed) {
    for (int round = 0; round < 4; ++round) {
      for (const ExperimentMethod& m : {ExperimentMethod::Clrvis(), ExperimentMethod::Drlhp()}) {
        rows.push_back(
            ReturnRow(m, seed, round, 100.0 * (round + 1),
                      m == ExperimentMethod::Clrvis() ? clrvis(seed, round) : drlhp(seed, round)));
      }
    }
    rows.push_back(ReturnRow(ExperimentMethod::Oracle(), seed, 0, 0, 100));  // not in a speed-up
  }
  return rows;
}

TEST(SpeedUpIntervalTest, ASpeedUpEverySeedSharesHasAPointInterval) {
  // DRLHP climbs to its best, 3, at round 3 (400 s); CLRVis is there from round 1 (200 s)
  const auto rows = Rows(
      5, [](int, int round) { return round >= 1 ? 3.0 : 0.0; },
      [](int, int round) { return static_cast<double>(round); });
  const SpeedUpInterval s = BootstrapSpeedUp(rows);
  ASSERT_TRUE(s.ratio.valid);
  EXPECT_DOUBLE_EQ(s.ratio.estimate, 2.0);
  EXPECT_DOUBLE_EQ(s.ratio.low, 2.0);
  EXPECT_DOUBLE_EQ(s.ratio.high, 2.0);
  EXPECT_DOUBLE_EQ(s.share_reached, 1.0);
  // the same bits every time
  EXPECT_EQ(BootstrapSpeedUp(rows).ratio.low, s.ratio.low);
}

TEST(SpeedUpIntervalTest, ASpeedUpThatRestsOnOneSeedIsUncertain) {
  // seed 0's CLRVis jumps to 10 at round 0; every other seed's CLRVis stays at 0. DRLHP reaches
  // 2 at round 3 on every seed. On all seeds CLRVis's mean (2 with 5 seeds) reaches DRLHP's best
  // at round 0; a resample without seed 0 never does.
  const auto rows = Rows(
      5, [](int seed, int) { return seed == 0 ? 10.0 : 0.0; },
      [](int, int round) { return round == 3 ? 2.0 : 0.0; });
  const SpeedUpInterval s = BootstrapSpeedUp(rows);
  ASSERT_TRUE(s.ratio.valid);
  EXPECT_DOUBLE_EQ(s.ratio.estimate, 4.0);  // 400 s against 100 s
  EXPECT_DOUBLE_EQ(s.ratio.low, 0.0);       // CLRVis never there
  EXPECT_DOUBLE_EQ(s.ratio.high, 4.0);
  // a resample reaches when it holds seed 0 at least once: 1 - (4/5)^5 = 0.67
  EXPECT_NEAR(s.share_reached, 0.67, 0.05);
}

TEST(SpeedUpIntervalTest, InvalidWithoutBothMethodsOrTwoSeeds) {
  auto flat = [](int, int) { return 1.0; };
  EXPECT_FALSE(BootstrapSpeedUp(Rows(1, flat, flat)).ratio.valid);
  std::vector<Row> only_clrvis;
  for (const Row& r : Rows(3, flat, flat)) {
    if (r.method == ExperimentMethod::Clrvis()) only_clrvis.push_back(r);
  }
  EXPECT_FALSE(BootstrapSpeedUp(only_clrvis).ratio.valid);
}

}  // namespace
}  // namespace clrvis::cli
