#include "deploy/experiment/experiment_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace clrvis::cli {
namespace {

// reference values: scipy 1.10 (Debian 12), stats.t.cdf and stats.ttest_ind(equal_var=False,
// alternative='greater')
TEST(ExperimentStatsTest, StudentTMatchesScipy) {
  const struct {
    double t, df, cdf;
  } cases[] = {{2.0, 5, 0.9490302605850709},
               {-1.3, 2.5, 0.15024339463535397},
               {0.5, 30, 0.6896384975574363},
               {10, 1, 0.9682744825694464},
               {0.0, 7, 0.5},
               {-4.2, 12.3, 0.0005843633914385468},
               {1e-3, 200, 0.5003984438494307}};
  for (const auto& c : cases) {
    EXPECT_NEAR(StudentTCdf(c.t, c.df), c.cdf, 1e-12 + 1e-10 * c.cdf) << c.t << " " << c.df;
  }
  EXPECT_TRUE(std::isnan(StudentTCdf(1.0, 0.0)));
  EXPECT_EQ(StudentTCdf(INFINITY, 3), 1.0);
}

TEST(ExperimentStatsTest, WelchMatchesScipyAndRefusesDegenerateSamples) {
  const std::vector<double> a = {-1.2, -0.8, -1.5, -0.9, -1.1, -1.0};
  const std::vector<double> b = {-1.9, -1.4, -2.5, -1.2, -2.0};
  const TTest w = WelchTest(a, b);
  ASSERT_TRUE(w.valid);
  EXPECT_NEAR(w.t, 2.8489944007838943, 1e-12);
  EXPECT_NEAR(w.df, 5.535259883775503, 1e-10);
  EXPECT_NEAR(w.p_greater, 0.015982058624463905, 1e-10);
  // the other way round: the complement
  EXPECT_NEAR(WelchTest(b, a).p_greater, 1 - 0.015982058624463905, 1e-10);
  EXPECT_FALSE(WelchTest({1.0}, b).valid);
  EXPECT_FALSE(WelchTest({1.0, 1.0}, {2.0, 2.0}).valid);  // no variance at all
  const Describe d = DescribeSample(a);
  EXPECT_EQ(d.n, 6);
  EXPECT_NEAR(d.mean, -1.0833333333333333, 1e-12);
  EXPECT_NEAR(d.median, -1.05, 1e-12);
}

// The paired test of per-seed differences against scipy.stats.ttest_rel(a, b,
// alternative='greater'); pairs of unequal counts, or differences that never vary, refused.
// reference: numpy, (mean a - mean b) / sqrt(((na - 1) var_a + (nb - 1) var_b) / (na + nb - 2))
TEST(ExperimentStatsTest, CohensDIsTheDifferenceOverThePooledSpreadWithItsInterval) {
  const std::vector<double> a = {-1.2, -0.8, -1.5, -0.9, -1.1, -1.0};
  const std::vector<double> b = {-1.9, -1.4, -2.5, -1.2, -2.0};
  const BootstrapInterval d = CohensD(a, b);
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.estimate, 1.837987301463492, 1e-12);
  EXPECT_LT(d.low, d.estimate);
  EXPECT_GT(d.high, d.estimate);
  EXPECT_GT(d.low, 0);  // clearly apart
  EXPECT_NEAR(CohensD(b, a).estimate, -d.estimate, 1e-12);
  const BootstrapInterval again = CohensD(a, b);  // from its fixed seed: the same bits
  EXPECT_EQ(again.low, d.low);
  EXPECT_EQ(again.high, d.high);
  EXPECT_FALSE(CohensD({1.0}, b).valid);
  // no spread at all: as far apart as can be
  EXPECT_EQ(CohensD({2.0, 2.0}, {1.0, 1.0}).estimate, INFINITY);
  EXPECT_EQ(CohensD({1.0, 1.0}, {1.0, 1.0}).estimate, 0);
}

TEST(ExperimentStatsTest, ThePairedTestMatchesScipy) {
  const std::vector<double> a = {1.2, 2.3, 3.1, 4.8, 5.0};
  const std::vector<double> b = {0.9, 2.0, 2.2, 4.1, 4.9};
  const TTest t = PairedTTest(a, b);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.t, 3.1299035602229477, 1e-12);
  EXPECT_EQ(t.df, 4);
  EXPECT_NEAR(t.p_greater, 0.017594264779503103, 1e-10);
  EXPECT_FALSE(PairedTTest(a, {1.0, 2.0}).valid);
  EXPECT_FALSE(PairedTTest({1.0, 2.0}, {0.0, 1.0}).valid);  // the same difference each time
}

// The exact signed-rank p, counted by hand: the sign assignments whose W+ is at least the one seen.
TEST(ExperimentStatsTest, TheSignedRankTestCountsEverySignAssignment) {
  // ahead on all 10 seeds: only the assignment seen is as extreme, 1 / 2^10
  std::vector<double> zero(10, 0.0), up;
  for (int k = 1; k <= 10; ++k) up.push_back(0.1 * k);
  SignedRankTest w = WilcoxonSignedRank(up, zero);
  ASSERT_TRUE(w.valid);
  EXPECT_EQ(w.n, 10);
  EXPECT_EQ(w.ahead, 10);
  EXPECT_EQ(w.w_plus, 55);
  EXPECT_DOUBLE_EQ(w.p_greater, 1.0 / 1024);
  // differences 1, -2, 3, 4, 5: W+ = 13; W- <= 2 for {}, {1}, {2}: 3 / 32
  w = WilcoxonSignedRank({1, -2, 3, 4, 5}, {0, 0, 0, 0, 0});
  EXPECT_EQ(w.w_plus, 13);
  EXPECT_DOUBLE_EQ(w.p_greater, 3.0 / 32);
  // ties share their average rank (1, 1, -1 at rank 2 each, 2 at 4), a zero left out: W+ = 8;
  // as large when at most one of the three ties is negative: 4 / 16
  w = WilcoxonSignedRank({1, 1, -1, 2, 7}, {0, 0, 0, 0, 7});
  EXPECT_EQ(w.n, 4);
  EXPECT_EQ(w.w_plus, 8);
  EXPECT_DOUBLE_EQ(w.p_greater, 4.0 / 16);
  // one seed far behind cannot outweigh nine ahead, as it does the mean: the t-test sees no
  // advantage, the ranks see it (negatives of total rank <= 10: 1 + 9 + 36 + 1 of 1024)
  std::vector<double> a(9, 1.0), b(10, 0.0);
  a.push_back(-1000);
  EXPECT_GT(PairedTTest(a, b).p_greater, 0.5);
  w = WilcoxonSignedRank(a, b);
  EXPECT_EQ(w.ahead, 9);
  EXPECT_DOUBLE_EQ(w.p_greater, 47.0 / 1024);
  EXPECT_FALSE(WilcoxonSignedRank({1.0, 2.0}, {1.0, 2.0}).valid);  // no difference at all
  EXPECT_FALSE(WilcoxonSignedRank({1.0}, {1.0, 2.0}).valid);
}

// Seeds that move both methods alike (a shared seed effect): resampled in pairs the interval is
// far narrower than resampled apart, and still holds the true difference.
TEST(ExperimentStatsTest, APairedBootstrapSeesThroughASharedSeedEffect) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> seed_effect(0.0, 1.0), noise(0.0, 0.05);
  std::vector<std::vector<double>> a, b;
  for (int s = 0; s < 10; ++s) {
    const double shared = seed_effect(rng);
    a.push_back({shared + 0.3 + noise(rng), shared + 0.3 + noise(rng)});
    b.push_back({shared + noise(rng), shared + noise(rng)});
  }
  const BootstrapInterval apart = BootstrapMeanDifference(a, b);
  const BootstrapInterval paired = PairedBootstrapMeanDifference(a, b);
  ASSERT_TRUE(apart.valid && paired.valid);
  EXPECT_DOUBLE_EQ(paired.estimate, apart.estimate);
  EXPECT_LT(paired.high - paired.low, 0.2 * (apart.high - apart.low));
  EXPECT_LT(paired.low, 0.3);
  EXPECT_GT(paired.high, 0.3);
  EXPECT_GT(paired.low, 0.0);
  EXPECT_FALSE(PairedBootstrapMeanDifference(a, {b[0], b[1]}).valid);  // not as many seeds
}

// Runs of two methods over 4 grid points: a is ahead by 0.5 everywhere plus seed noise. The
// interval holds the true difference, excludes 0, narrows with more seeds, and repeats.
TEST(ExperimentStatsTest, TheBootstrapIntervalCoversTheDifferenceAndRepeats) {
  auto runs = [](int seeds, double offset, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.3);
    std::vector<std::vector<double>> out(seeds, std::vector<double>(4));
    for (auto& run : out) {
      for (int p = 0; p < 4; ++p) run[p] = -2.0 + 0.3 * p + offset + noise(rng);
    }
    return out;
  };
  const auto a = runs(10, 0.5, 1), b = runs(10, 0.0, 2);
  const BootstrapInterval i = BootstrapMeanDifference(a, b);
  ASSERT_TRUE(i.valid);
  EXPECT_EQ(i.resamples, 10000);
  EXPECT_LT(i.low, i.estimate);
  EXPECT_GT(i.high, i.estimate);
  EXPECT_GT(i.low, 0.0);
  EXPECT_LT(i.low, 0.5);
  EXPECT_GT(i.high, 0.5);
  const BootstrapInterval again = BootstrapMeanDifference(a, b);
  EXPECT_EQ(again.low, i.low);
  EXPECT_EQ(again.high, i.high);
  const BootstrapInterval wide = BootstrapMeanDifference(runs(3, 0.5, 1), runs(3, 0.0, 2));
  EXPECT_GT(wide.high - wide.low, i.high - i.low);
  // no difference: the interval straddles 0
  const BootstrapInterval none = BootstrapMeanDifference(runs(10, 0.0, 3), runs(10, 0.0, 4));
  EXPECT_LT(none.low, 0.0);
  EXPECT_GT(none.high, 0.0);
  // ragged or too few runs
  auto ragged = a;
  ragged[3].pop_back();
  EXPECT_FALSE(BootstrapMeanDifference(ragged, b).valid);
  EXPECT_FALSE(BootstrapMeanDifference({a[0]}, b).valid);
}

}  // namespace
}  // namespace clrvis::cli
