// MethodComparison: two methods of an experiment at equal human time, seed by seed: their runs'
// returns on the rounds every seed of both has (feedback methods charged the same seconds a
// round reach the same human time at the same round), their final returns, and the statistics
// of experiment_stats.h on them: the mean difference over the grid with its bootstrap interval,
// unpaired and paired by seed, Welch's and the paired one-sided t-test of the final returns,
// Cohen's d of the final returns with its interval, and Wilcoxon's signed-rank test of the
// final returns paired by seed (no one seed can carry it). The report's equal-time sections, the
// ablation and the noise tables are made of these. Plain values.
#pragma once

#include <string>
#include <vector>

#include "deploy/experiment/experiment_method.h"
#include "deploy/experiment/experiment_report.h"
#include "deploy/experiment/experiment_stats.h"

namespace clrvis::cli {

struct MethodComparison {
  ExperimentMethod a, b;
  std::vector<int> grid;          // rounds, the initial policy's left out (shared by both)
  std::vector<double> finals[2];  // a's and b's final returns (grid.back()), by seed
  size_t paired_seeds = 0;        // seeds both ran
  BootstrapInterval diff, paired_diff, effect;  // effect: Cohen's d of the finals
  TTest welch, paired;
  SignedRankTest signed_rank;  // of the final returns, paired by seed

  bool comparable() const { return !grid.empty(); }
  // "a is better than b" at 95%: the unpaired interval above 0 and Welch's p < 0.05 (the
  // report's H1), and the same paired by seed
  bool holds() const { return diff.valid && welch.valid && diff.low > 0 && welch.p_greater < 0.05; }
  bool paired_holds() const {
    return paired_diff.valid && paired.valid && paired_diff.low > 0 && paired.p_greater < 0.05;
  }
  // the other way round: b better than a at 95%, paired
  bool paired_reversed() const {
    return paired_diff.valid && paired.valid && paired_diff.high < 0 && paired.p_greater > 0.95;
  }
};

// a against b from the experiment's rows; not comparable() when one has no rows or they share
// no round
MethodComparison CompareAtEqualTime(const std::vector<Row>& rows, const ExperimentMethod& a,
                                    const ExperimentMethod& b);

// Full CLRVis against each ablation the summary has, in the methods' order.
std::vector<MethodComparison> AblationComparisons(const std::vector<Row>& rows,
                                                  const Summary& summary);
// Each noise level's CLRVis (the noise-free one too) against DRLHP, if the summary has a noisy
// one.
std::vector<MethodComparison> NoiseComparisons(const std::vector<Row>& rows,
                                               const Summary& summary);

// A Markdown table, a row per comparable comparison: a and b, seeds, the final returns, the
// paired mean difference over the grid with its interval, the paired p, Cohen's d with its
// interval and `verdict`: whether a is better paired by seed. With `labels` (one per
// comparison), a first column `label_heading` holds them.
std::string ComparisonTable(const std::vector<MethodComparison>& comparisons,
                            const std::string& verdict, const std::string& label_heading = "",
                            const std::vector<std::string>& labels = {});

}  // namespace clrvis::cli
