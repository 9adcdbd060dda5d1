#include "deploy/experiment/break_even.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "core/files.h"
#include "deploy/experiment/experiment_stats.h"
#include "deploy/experiment/human_time_tables.h"

namespace clrvis::cli {
namespace {

using Kind = ExperimentMethod::Kind;

// Each seed's return after its last round, in seed order.
std::vector<double> Finals(const std::vector<Row>& rows, const ExperimentMethod& method) {
  std::vector<double> out;
  for (const auto& [seed, last] : LastRounds(rows, method)) out.push_back(last.oracle_return);
  return out;
}

double Mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return x.empty() ? NAN : s / x.size();
}

// s* as a number on the real line for quantiles: a bound below is -inf, above +inf.
double Ordered(const BoundedSeconds& b) {
  if (b.kind == BoundedSeconds::Kind::kBelow) return -std::numeric_limits<double>::infinity();
  if (b.kind == BoundedSeconds::Kind::kAbove) return std::numeric_limits<double>::infinity();
  return b.seconds;
}

BoundedSeconds FromOrdered(double v, double lowest, double highest) {
  if (v == -std::numeric_limits<double>::infinity()) {
    return {BoundedSeconds::Kind::kBelow, lowest};
  }
  if (v == std::numeric_limits<double>::infinity()) return {BoundedSeconds::Kind::kAbove, highest};
  return {BoundedSeconds::Kind::kValue, v};
}

// The q-quantile of sorted values (the nearest rank: bounds stay bounds).
double Quantile(const std::vector<double>& sorted, double q) {
  const size_t k = static_cast<size_t>(std::floor(q * (sorted.size() - 1) + 0.5));
  return sorted[std::min(k, sorted.size() - 1)];
}

std::vector<double> Resample(const std::vector<double>& x, std::mt19937_64* rng) {
  std::uniform_int_distribution<size_t> pick(0, x.size() - 1);
  std::vector<double> out(x.size());
  for (double& v : out) v = x[pick(*rng)];
  return out;
}

}  // namespace

std::string BoundedSeconds::Text() const {
  char buf[64];
  switch (kind) {
    case Kind::kValue:
      std::snprintf(buf, sizeof(buf), "%.0f", seconds);
      break;
    case Kind::kBelow:
      std::snprintf(buf, sizeof(buf), "<= %.0f", seconds);
      break;
    case Kind::kAbove:
      std::snprintf(buf, sizeof(buf), "> %.0f", seconds);
      break;
  }
  return buf;
}

BoundedSeconds CrossingSeconds(const std::vector<int>& per_round, const std::vector<double>& means,
                               double target, double seconds_per_comparison) {
  const double lowest = seconds_per_comparison * per_round.front();
  if (means.front() >= target) return {BoundedSeconds::Kind::kBelow, lowest};
  for (size_t k = 0; k + 1 < means.size(); ++k) {
    if (means[k] < target && means[k + 1] >= target) {
      const double t = (target - means[k]) / (means[k + 1] - means[k]);
      const double log_b =
          std::log(per_round[k]) + t * (std::log(per_round[k + 1]) - std::log(per_round[k]));
      return {BoundedSeconds::Kind::kValue, seconds_per_comparison * std::exp(log_b)};
    }
  }
  return {BoundedSeconds::Kind::kAbove, seconds_per_comparison * per_round.back()};
}

BreakEven AnalyseBreakEven(const std::vector<Row>& rows,
                           const std::map<int, double>& modelled_seconds,
                           double seconds_per_comparison, int resamples, uint64_t seed) {
  BreakEven out;
  out.resamples = resamples;
  std::vector<ExperimentMethod> methods;
  for (const Row& r : rows) {
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) {
      methods.push_back(r.method);
    }
  }
  std::sort(methods.begin(), methods.end());
  for (const ExperimentMethod& m : methods) {
    std::vector<double> finals = Finals(rows, m);
    if (finals.empty()) continue;
    const Describe d = DescribeSample(finals);
    if (m.kind == Kind::kDrlhp && m.drlhp_per_round > 0) {
      out.drlhp.push_back(
          {m.drlhp_per_round, seconds_per_comparison * m.drlhp_per_round, finals, d.mean, d.se});
    } else if (m.kind == Kind::kClrvis && m.ranked_clusters > 0) {
      MResult r;
      r.ranked_clusters = m.ranked_clusters;
      r.finals = finals;
      r.mean = d.mean;
      r.se = d.se;
      const auto it = modelled_seconds.find(m.ranked_clusters);
      r.modelled_seconds = it == modelled_seconds.end() ? NAN : it->second;
      out.clrvis.push_back(r);
    }
  }
  if (out.drlhp.size() < 2) {
    out.problem = "fewer than two DRLHP budgets (drlhp-rB jobs) finished";
    return out;
  }
  if (out.clrvis.empty()) {
    out.problem = "no CLRVis job at a given M (clrvis-mM) finished";
    return out;
  }
  std::vector<int> budgets;
  std::vector<double> means;
  for (const BudgetResult& b : out.drlhp) {
    budgets.push_back(b.per_round);
    means.push_back(b.mean);
  }
  const double lowest = seconds_per_comparison * budgets.front();
  const double highest = seconds_per_comparison * budgets.back();
  for (size_t i = 0; i < out.clrvis.size(); ++i) {
    MResult& r = out.clrvis[i];
    r.break_even = CrossingSeconds(budgets, means, r.mean, seconds_per_comparison);
    // one stream per M: the same numbers whatever else the experiment holds
    std::mt19937_64 rng(seed * 1000003 + static_cast<uint64_t>(r.ranked_clusters));
    std::vector<double> draws;
    int cheaper = 0, dearer = 0;
    for (int k = 0; k < resamples; ++k) {
      std::vector<double> resampled;
      for (const BudgetResult& b : out.drlhp) resampled.push_back(Mean(Resample(b.finals, &rng)));
      const double target = Mean(Resample(r.finals, &rng));
      const BoundedSeconds s = CrossingSeconds(budgets, resampled, target, seconds_per_comparison);
      draws.push_back(Ordered(s));
      if (std::isfinite(r.modelled_seconds)) {
        const double t = r.modelled_seconds;
        switch (s.kind) {
          case BoundedSeconds::Kind::kValue:
            (t < s.seconds ? cheaper : dearer) += 1;
            break;
          case BoundedSeconds::Kind::kAbove:  // s* > bound: known only for t <= bound
            if (t <= s.seconds) ++cheaper;
            break;
          case BoundedSeconds::Kind::kBelow:  // s* <= bound: known only for t >= bound
            if (t >= s.seconds) ++dearer;
            break;
        }
      }
    }
    std::sort(draws.begin(), draws.end());
    r.low = FromOrdered(Quantile(draws, 0.025), lowest, highest);
    r.high = FromOrdered(Quantile(draws, 0.975), lowest, highest);
    const bool modelled = std::isfinite(r.modelled_seconds);
    r.p_cheaper = modelled ? static_cast<double>(cheaper) / resamples : NAN;
    r.p_dearer = modelled ? static_cast<double>(dearer) / resamples : NAN;
  }
  return out;
}

StatusOr<std::map<int, double>> ReadRankingSeconds(const std::string& table,
                                                   const std::string& env) {
  CLRVIS_ASSIGN_OR_RETURN(const auto by_env, ReadRankingTable(table));
  const auto rows = by_env.find(env);
  if (rows == by_env.end()) return InvalidArgument(table + ": no row for env '" + env + "'");
  std::map<int, double> out;
  for (const auto& [m, seconds] : rows->second) {
    if (m > 1000 || !(seconds.mean > 0)) {
      return InvalidArgument(table + ": " + env + " at M = " + std::to_string(m) +
                             ": expected M in [1, 1000] and a positive mean_s");
    }
    out[m] = seconds.mean;
  }
  return out;
}

Status WriteBreakEven(const std::string& dir, const BreakEven& b) {
  std::ostringstream m;
  m << kBreakEvenCsvHeader << "\n";
  auto bound = [](const BoundedSeconds& s) {
    return s.kind == BoundedSeconds::Kind::kValue   ? ""
           : s.kind == BoundedSeconds::Kind::kBelow ? "at_most"
                                                    : "above";
  };
  for (const MResult& r : b.clrvis) {
    char line[512];
    std::snprintf(line, sizeof(line), "%d,%zu,%.4f,%.4f,%.1f,%.1f,%s,%.1f,%s,%.1f,%s,%.3f,%.3f\n",
                  r.ranked_clusters, r.finals.size(), r.mean, r.se, r.modelled_seconds,
                  r.break_even.seconds, bound(r.break_even), r.low.seconds, bound(r.low),
                  r.high.seconds, bound(r.high), r.p_cheaper, r.p_dearer);
    m << line;
  }
  std::ostringstream d;
  d << "per_round,seconds_per_round,seeds,drlhp_final_mean,drlhp_final_se\n";
  for (const BudgetResult& r : b.drlhp) {
    char line[256];
    std::snprintf(line, sizeof(line), "%d,%.1f,%zu,%.4f,%.4f\n", r.per_round, r.seconds_per_round,
                  r.finals.size(), r.mean, r.se);
    d << line;
  }
  CLRVIS_RETURN_IF_ERROR(ReplaceFile(dir + "/break_even.csv", m.str()));
  return ReplaceFile(dir + "/drlhp_budgets.csv", d.str());
}

std::string BreakEvenSection(const BreakEven& b, double seconds_per_comparison) {
  std::ostringstream o;
  o << "## Break-even human time of a ranking\n\n";
  if (!b.problem.empty()) {
    o << "No analysis: " << b.problem << ".\n";
    return o.str();
  }
  char line[512];
  o << "DRLHP's final return at B comparisons a round (" << seconds_per_comparison
    << " s each), mean ± s.e. over seeds:\n\n| B | seconds a round | seeds | final return |\n"
       "|---|---|---|---|\n";
  for (const BudgetResult& r : b.drlhp) {
    std::snprintf(line, sizeof(line), "| %d | %.0f | %zu | %.3f ± %.3f |\n", r.per_round,
                  r.seconds_per_round, r.finals.size(), r.mean, r.se);
    o << line;
  }
  o << "\nCLRVis beats DRLHP at equal human time while a ranking of M clusters costs less than "
       "s* seconds (DRLHP's curve interpolated in log B; a bound where s* lies outside the "
       "budgets run; 95% interval from "
    << b.resamples
    << " bootstrap resamples of the seeds). *Modelled* is the human-time model's seconds of "
       "an M-ranking (results/human_time/); *P below* and *P above* the shares of resamples in "
       "which it is known to be below s* (CLRVis ahead at its modelled time) and above it "
       "(DRLHP ahead); they need not add to 1 where s* is only a bound.\n\n"
       "| M | seeds | CLRVis final return | s* (s) | 95% interval | modelled (s) | P below | "
       "P above | at its modelled time |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const MResult& r : b.clrvis) {
    std::string verdict = "no model";
    char modelled[32] = "-", below[32] = "-", above[32] = "-";
    if (std::isfinite(r.modelled_seconds)) {
      std::snprintf(modelled, sizeof(modelled), "%.0f", r.modelled_seconds);
      std::snprintf(below, sizeof(below), "%.2f", r.p_cheaper);
      std::snprintf(above, sizeof(above), "%.2f", r.p_dearer);
      verdict = r.p_cheaper >= 0.95               ? "CLRVis ahead (95%)"
                : r.p_dearer >= 0.95              ? "DRLHP ahead (95%)"
                : r.p_cheaper + r.p_dearer < 0.95 ? "not resolved (beyond the budgets run)"
                                                  : "not resolved";
    }
    std::snprintf(
        line, sizeof(line), "| %d | %zu | %.3f ± %.3f | %s | [%s, %s] | %s | %s | %s | %s |\n",
        r.ranked_clusters, r.finals.size(), r.mean, r.se, r.break_even.Text().c_str(),
        r.low.Text().c_str(), r.high.Text().c_str(), modelled, below, above, verdict.c_str());
    o << line;
  }
  return o.str();
}

}  // namespace clrvis::cli
