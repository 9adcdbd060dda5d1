// The break-even human time of a ranking: whatever a ranking really costs a person, when does
// CLRVis beat DRLHP at equal human time? From a break-even experiment
// (deploy/experiment/experiment_plan.h: CLRVis at several M, DRLHP at several comparisons per
// round, the same rounds and seeds):
//   - DRLHP's final return R_D(b) at b comparisons a round, interpolated linearly in log b
//     between the budgets run (never extrapolated);
//   - CLRVis's final return R_C(M) (the return after its last round; it does not depend on
//     what a ranking is charged);
//   - at equal human time one ranking buys b = s / seconds_per_comparison comparisons, so
//     CLRVis wins while s < s*(M) = seconds_per_comparison * b*, the smallest b with
//     R_D(b) >= R_C(M). Below the smallest budget run or beyond the largest, s* is censored:
//     only a bound is known.
//   - its uncertainty: a seeded bootstrap over seeds (each method's seeds resampled with
//     replacement), the 2.5% and 97.5% quantiles of s*, and the shares of resamples in which
//     the modelled seconds of an M-ranking (results/human_time/) are known to be below s* and
//     known to be above it (a bound leaves it unknown when the modelled time lies beyond it).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/status.h"
#include "deploy/experiment/experiment_report.h"

namespace clrvis::cli {

struct BudgetResult {
  int per_round = 0;  // comparisons
  double seconds_per_round = 0;
  std::vector<double> finals;  // per seed, in seed order
  double mean = 0, se = 0;
};

// A break-even time: a value, or a bound when it lies outside the budgets run.
struct BoundedSeconds {
  enum class Kind { kValue, kBelow, kAbove };  // kBelow: s* <= value; kAbove: s* > value
  Kind kind = Kind::kValue;
  double seconds = 0;
  std::string Text() const;  // "123", "<= 30", "> 300"
};

struct MResult {
  int ranked_clusters = 0;
  std::vector<double> finals;
  double mean = 0, se = 0;
  double modelled_seconds = 0;  // NaN: no human-time model for this M
  BoundedSeconds break_even;    // from the means
  BoundedSeconds low, high;     // the bootstrap's 95% interval
  // shares of resamples in which the modelled seconds are known to be below s* (CLRVis ahead
  // at its modelled time) and known to be at or above it; the rest fall in a bound (NaN: no
  // model)
  double p_cheaper = 0, p_dearer = 0;
};

struct BreakEven {
  std::vector<BudgetResult> drlhp;  // by budget
  std::vector<MResult> clrvis;      // by M
  int resamples = 0;
  std::string problem;  // why there is no analysis (fewer than two budgets, no CLRVis), or ""
};

// The smallest budget at which the interpolated DRLHP curve reaches `target`.
BoundedSeconds CrossingSeconds(const std::vector<int>& per_round, const std::vector<double>& means,
                               double target, double seconds_per_comparison);

BreakEven AnalyseBreakEven(const std::vector<Row>& rows,
                           const std::map<int, double>& modelled_seconds,
                           double seconds_per_comparison, int resamples = 2000, uint64_t seed = 0);

// The seconds per ranking by M for `env` from `clrvis human-time`'s table.csv (mean_s), read
// strictly (ReadRankingTable); every M in [1, 1000], every mean positive.
StatusOr<std::map<int, double>> ReadRankingSeconds(const std::string& table,
                                                   const std::string& env);

// break_even.csv's header: a row per M
constexpr const char* kBreakEvenCsvHeader =
    "ranked_clusters,seeds,clrvis_final_mean,clrvis_final_se,modelled_seconds,"
    "break_even_seconds,break_even_bound,low_seconds,low_bound,high_seconds,high_bound,"
    "p_modelled_below,p_modelled_above";
// break_even.csv (per M) and drlhp_budgets.csv (per budget) in `dir`.
Status WriteBreakEven(const std::string& dir, const BreakEven& b);
// The report's section, in markdown.
std::string BreakEvenSection(const BreakEven& b, double seconds_per_comparison);

}  // namespace clrvis::cli
