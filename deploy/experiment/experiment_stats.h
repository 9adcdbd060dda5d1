// The statistics of `clrvis experiment`'s report: is CLRVis's return higher than DRLHP's at
// equal human time, beyond what the spread over seeds explains?
//   - Welch's t-test (unequal variances, Welch-Satterthwaite degrees of freedom), one-sided:
//     the probability of a difference of means at least this large if the true means were
//     equal; Student's t distribution through the regularised incomplete beta function
//     (continued fraction, modified Lentz);
//   - a percentile bootstrap interval of the difference of mean returns, averaged over the
//     points of an equal-human-time grid: the seeds of each method resampled with replacement,
//     independently (the two methods' runs as independent samples), from a fixed seed so the
//     report is the same bits every time;
//   - the same two paired by seed (a seed's methods share their env seed and initial policy):
//     the one-sided t-test of the per-seed differences, and the bootstrap resampling seeds, each
//     with both its methods' runs.
//   - an effect size: Cohen's d of the final returns (the difference of means over the pooled
//     standard deviation), with its percentile bootstrap interval (each method's seeds resampled).
//   - a test a single seed cannot dominate: Wilcoxon's signed-rank test of the per-seed
//     differences, one-sided, its p exact (every assignment of signs to the ranks counted).
// Pure functions; no DDS, no files.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace clrvis::cli {

struct Describe {
  int n = 0;
  double mean = 0, se = 0, median = 0;  // se: sample std / sqrt(n) (0 for n < 2)
};
Describe DescribeSample(const std::vector<double>& x);

// P(T <= t) for Student's t with `df` > 0 degrees of freedom.
double StudentTCdf(double t, double df);

struct TTest {
  double t = 0, df = 0;
  double p_greater = 1;  // one-sided: H0 mean(a) <= mean(b) against mean(a) > mean(b)
  bool valid = false;    // false with fewer than 2 values on a side or no variance at all
};
TTest WelchTest(const std::vector<double>& a, const std::vector<double>& b);
// a[i] and b[i] of the same seed: the test of the mean of a[i] - b[i] (df = n - 1); invalid
// unless both have the same n >= 2 and the differences vary
TTest PairedTTest(const std::vector<double>& a, const std::vector<double>& b);

// Wilcoxon's signed-rank test of a[i] - b[i] (the same seed's): the differences' absolute values
// ranked (ties: their average rank; zeros left out), W+ the sum of the positive ones' ranks, and
// P(W+ >= observed) when each sign is + or - with probability 1/2, exact. Invalid unless both
// have the same n and at least one difference is not 0.
struct SignedRankTest {
  int n = 0;          // the differences not 0
  int ahead = 0;      // of those, the positive ones
  double w_plus = 0;  // the sum of their ranks
  double p_greater = 1;
  bool valid = false;
};
SignedRankTest WilcoxonSignedRank(const std::vector<double>& a, const std::vector<double>& b);

// a[seed][point], b[seed][point]: each method's return per seed at the same grid points (every
// seed has every point). The statistic: mean over points of (mean over a's seeds - mean over
// b's seeds). Its value and the [alpha/2, 1 - alpha/2] percentile interval over `resamples`.
struct BootstrapInterval {
  double estimate = 0, low = 0, high = 0;
  int resamples = 0;
  bool valid = false;  // false without a point or with fewer than 2 seeds on a side
};
BootstrapInterval BootstrapMeanDifference(const std::vector<std::vector<double>>& a,
                                          const std::vector<std::vector<double>>& b,
                                          int resamples = 10000, double alpha = 0.05,
                                          uint64_t seed = 1);
// ... with a[i] and b[i] of the same seed, resampled together (invalid unless a and b have as
// many seeds)
BootstrapInterval PairedBootstrapMeanDifference(const std::vector<std::vector<double>>& a,
                                                const std::vector<std::vector<double>>& b,
                                                int resamples = 10000, double alpha = 0.05,
                                                uint64_t seed = 1);

// Any statistic of n seeds (statistic(indices): the seeds drawn, with repeats) and its
// percentile interval over `resamples` draws of n seeds with replacement; invalid for n < 2.
// A statistic must not be NaN.
BootstrapInterval BootstrapOverSeeds(
    size_t n, const std::function<double(const std::vector<size_t>&)>& statistic,
    int resamples = 10000, double alpha = 0.05, uint64_t seed = 1);

// Cohen's d of a against b, (mean a - mean b) / pooled s.d., and its bootstrap interval (each
// side's values resampled; a resample without spread is +-inf, or 0 with no difference);
// invalid with fewer than 2 values on a side
BootstrapInterval CohensD(const std::vector<double>& a, const std::vector<double>& b,
                          int resamples = 10000, double alpha = 0.05, uint64_t seed = 1);

}  // namespace clrvis::cli
