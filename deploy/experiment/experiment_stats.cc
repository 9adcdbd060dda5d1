#include "deploy/experiment/experiment_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace clrvis::cli {

Describe DescribeSample(const std::vector<double>& x) {
  Describe d;
  d.n = static_cast<int>(x.size());
  if (d.n == 0) return d;
  for (double v : x) d.mean += v / d.n;
  double ss = 0;
  for (double v : x) ss += (v - d.mean) * (v - d.mean);
  d.se = d.n > 1 ? std::sqrt(ss / (d.n - 1) / d.n) : 0;
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  d.median = d.n % 2 ? sorted[d.n / 2] : 0.5 * (sorted[d.n / 2 - 1] + sorted[d.n / 2]);
  return d;
}

namespace {

// The continued fraction of the incomplete beta function (modified Lentz), for x < (a + 1) /
// (a + b + 2) where it converges fast.
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double f = d;
  for (int m = 1; m <= 1000; ++m) {
    // the even step, then the odd one
    const double even = m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
    d = 1 + even * d;
    c = 1 + even / c;
    if (std::abs(d) < kTiny) d = kTiny;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    f *= d * c;
    const double odd = -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
    d = 1 + odd * d;
    c = 1 + odd / c;
    if (std::abs(d) < kTiny) d = kTiny;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double step = d * c;
    f *= step;
    if (std::abs(step - 1) < kEps) break;
  }
  return f;
}

// I_x(a, b), the regularised incomplete beta function
double RegularisedBeta(double x, double a, double b) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1) / (a + b + 2)) return std::exp(log_front) * BetaContinuedFraction(a, b, x) / a;
  return 1 - std::exp(log_front) * BetaContinuedFraction(b, a, 1 - x) / b;
}

}  // namespace

double StudentTCdf(double t, double df) {
  if (std::isnan(t) || !(df > 0)) return std::numeric_limits<double>::quiet_NaN();
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  // P(|T| > |t|) = I_{df / (df + t^2)}(df / 2, 1 / 2)
  const double tail = 0.5 * RegularisedBeta(df / (df + t * t), df / 2, 0.5);
  return t > 0 ? 1 - tail : tail;
}

TTest WelchTest(const std::vector<double>& a, const std::vector<double>& b) {
  TTest w;
  const Describe da = DescribeSample(a), db = DescribeSample(b);
  if (da.n < 2 || db.n < 2) return w;
  const double va = da.se * da.se, vb = db.se * db.se;  // variance of each mean
  if (!(va + vb > 0)) return w;
  w.t = (da.mean - db.mean) / std::sqrt(va + vb);
  w.df = (va + vb) * (va + vb) / (va * va / (da.n - 1) + vb * vb / (db.n - 1));
  w.p_greater = 1 - StudentTCdf(w.t, w.df);
  w.valid = true;
  return w;
}

TTest PairedTTest(const std::vector<double>& a, const std::vector<double>& b) {
  TTest w;
  if (a.size() != b.size() || a.size() < 2) return w;
  std::vector<double> d(a.size());
  for (size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  const Describe dd = DescribeSample(d);
  if (!(dd.se > 0)) return w;
  w.t = dd.mean / dd.se;
  w.df = dd.n - 1;
  w.p_greater = 1 - StudentTCdf(w.t, w.df);
  w.valid = true;
  return w;
}

SignedRankTest WilcoxonSignedRank(const std::vector<double>& a, const std::vector<double>& b) {
  SignedRankTest w;
  if (a.size() != b.size()) return w;
  std::vector<double> d;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i]) d.push_back(a[i] - b[i]);
  }
  // exact up to 200 differences (the distribution over n(n + 1) doubled rank sums)
  if (d.empty() || d.size() > 200) return w;
  std::sort(d.begin(), d.end(), [](double x, double y) { return std::abs(x) < std::abs(y); });
  const size_t n = d.size();
  // doubled ranks, integers: a tie group at ranks i..j gets i + j each
  std::vector<int> rank2(n);
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j + 1 < n && std::abs(d[j + 1]) == std::abs(d[i])) ++j;
    for (size_t k = i; k <= j; ++k) rank2[k] = static_cast<int>(i + 1 + j + 1);
    i = j + 1;
  }
  int observed = 0, total = 0;
  for (size_t k = 0; k < n; ++k) {
    total += rank2[k];
    if (d[k] > 0) observed += rank2[k], ++w.ahead;
  }
  // P(sum = s) over the 2^n sign assignments, one rank at a time
  std::vector<double> p(static_cast<size_t>(total) + 1, 0.0);
  p[0] = 1;
  int reach = 0;
  for (size_t k = 0; k < n; ++k) {
    reach += rank2[k];
    for (int s2 = reach; s2 >= 0; --s2) {
      const double with = s2 >= rank2[k] ? p[static_cast<size_t>(s2 - rank2[k])] : 0.0;
      p[static_cast<size_t>(s2)] = 0.5 * (p[static_cast<size_t>(s2)] + with);
    }
  }
  w.n = static_cast<int>(n);
  w.w_plus = observed / 2.0;
  w.p_greater = 0;
  for (int s2 = observed; s2 <= total; ++s2) w.p_greater += p[static_cast<size_t>(s2)];
  w.p_greater = std::min(1.0, w.p_greater);
  w.valid = true;
  return w;
}

namespace {

// The percentile bootstrap of statistic(ia, ib), ia and ib indices into the na seeds of a and
// the nb of b (paired: the same seeds on both sides). Its draws: per resample, na indices of a,
// then (unpaired) nb of b, from one stream.
template <typename Statistic>
BootstrapInterval Bootstrap(size_t na, size_t nb, bool paired, const Statistic& statistic,
                            int resamples, double alpha, uint64_t seed) {
  BootstrapInterval out;
  if (na < 2 || nb < 2 || resamples < 1 || (paired && na != nb)) return out;
  std::vector<size_t> ia(na), ib(nb);
  for (size_t i = 0; i < na; ++i) ia[i] = i;
  for (size_t i = 0; i < nb; ++i) ib[i] = i;
  out.estimate = statistic(ia, ib);
  std::mt19937_64 rng(seed);
  std::vector<double> draws(static_cast<size_t>(resamples));
  for (double& draw : draws) {
    for (size_t& i : ia) i = static_cast<size_t>(rng() % na);
    if (paired) {
      ib = ia;  // each seed drawn with both its runs
    } else {
      for (size_t& i : ib) i = static_cast<size_t>(rng() % nb);
    }
    draw = statistic(ia, ib);
  }
  std::sort(draws.begin(), draws.end());
  auto quantile = [&](double q) {  // linear interpolation between order statistics
    const double at = q * (draws.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(at));
    const size_t hi = std::min(lo + 1, draws.size() - 1);
    if (draws[lo] == draws[hi]) return draws[lo];  // also an infinite one
    return draws[lo] + (at - lo) * (draws[hi] - draws[lo]);
  };
  out.low = quantile(alpha / 2);
  out.high = quantile(1 - alpha / 2);
  out.resamples = resamples;
  out.valid = true;
  return out;
}

BootstrapInterval MeanDifference(const std::vector<std::vector<double>>& a,
                                 const std::vector<std::vector<double>>& b, bool paired,
                                 int resamples, double alpha, uint64_t seed) {
  if (a.empty() || b.empty() || a[0].empty()) return {};
  const size_t points = a[0].size();
  for (const auto* side : {&a, &b}) {
    for (const std::vector<double>& run : *side) {
      if (run.size() != points) return {};
    }
  }
  // the mean over points of the difference of the chosen seeds' means
  auto statistic = [&](const std::vector<size_t>& ia, const std::vector<size_t>& ib) {
    double total = 0;
    for (size_t p = 0; p < points; ++p) {
      double ma = 0, mb = 0;
      for (size_t i : ia) ma += a[i][p] / ia.size();
      for (size_t i : ib) mb += b[i][p] / ib.size();
      total += (ma - mb) / points;
    }
    return total;
  };
  return Bootstrap(a.size(), b.size(), paired, statistic, resamples, alpha, seed);
}

}  // namespace

BootstrapInterval BootstrapOverSeeds(
    size_t n, const std::function<double(const std::vector<size_t>&)>& statistic, int resamples,
    double alpha, uint64_t seed) {
  return Bootstrap(
      n, n, /*paired=*/true,
      [&statistic](const std::vector<size_t>& ia, const std::vector<size_t>&) {
        return statistic(ia);
      },
      resamples, alpha, seed);
}

BootstrapInterval BootstrapMeanDifference(const std::vector<std::vector<double>>& a,
                                          const std::vector<std::vector<double>>& b, int resamples,
                                          double alpha, uint64_t seed) {
  return MeanDifference(a, b, /*paired=*/false, resamples, alpha, seed);
}

BootstrapInterval PairedBootstrapMeanDifference(const std::vector<std::vector<double>>& a,
                                                const std::vector<std::vector<double>>& b,
                                                int resamples, double alpha, uint64_t seed) {
  return MeanDifference(a, b, /*paired=*/true, resamples, alpha, seed);
}

BootstrapInterval CohensD(const std::vector<double>& a, const std::vector<double>& b, int resamples,
                          double alpha, uint64_t seed) {
  auto statistic = [&](const std::vector<size_t>& ia, const std::vector<size_t>& ib) {
    double ma = 0, mb = 0;
    for (size_t i : ia) ma += a[i] / ia.size();
    for (size_t i : ib) mb += b[i] / ib.size();
    double ss = 0;
    for (size_t i : ia) ss += (a[i] - ma) * (a[i] - ma);
    for (size_t i : ib) ss += (b[i] - mb) * (b[i] - mb);
    const double sd = std::sqrt(ss / static_cast<double>(ia.size() + ib.size() - 2));
    if (sd > 0) return (ma - mb) / sd;
    const double diff = ma - mb;  // no spread at all: as far apart as can be, or the same
    return diff > 0 ? INFINITY : diff < 0 ? -INFINITY : 0.0;
  };
  return Bootstrap(a.size(), b.size(), /*paired=*/false, statistic, resamples, alpha, seed);
}

}  // namespace clrvis::cli
