// The paper's H2 from the long-term folders (DRLHP given a total of comparisons over the run, on
// its own schedule, beside CLRVis run longer): "in high human-time regimes DRLHP eventually
// recovers similar or better rewards than CLRVis". Per DRLHP budget: its human seconds, its
// final return against CLRVis's final, the difference paired by seed with its bootstrap
// interval, the one-sided paired p that DRLHP is above and the signed-rank test, and whether
// DRLHP ends better, worse or indistinguishable at 95%.
#pragma once

#include <string>
#include <vector>

#include "deploy/experiment/experiment_data.h"
#include "deploy/experiment/experiment_stats.h"
#include "deploy/experiment/table_cells.h"

namespace clrvis::cli {

struct H2Comparison {
  ExperimentMethod drlhp;
  double drlhp_seconds = 0, clrvis_seconds = 0;  // the last round's, mean over the seeds
  PairedValues finals;                           // at: DRLHP's, from: CLRVis's, by seed
  BootstrapInterval change;                      // DRLHP - CLRVis, paired
  TTest paired;                                  // DRLHP above CLRVis
  SignedRankTest signed_rank;
  // at 95% as H1's verdicts are: the paired interval clear of 0 and the paired test too
  bool drlhp_better() const {
    return change.valid && paired.valid && change.low > 0 && paired.p_greater < 0.05;
  }
  bool drlhp_worse() const {
    return change.valid && paired.valid && change.high < 0 && paired.p_greater > 0.95;
  }
};

// each DRLHP budget of `e` against full CLRVis, by budget; empty without both on 2 seeds
std::vector<H2Comparison> H2Comparisons(const ExperimentData& e);

// "" when no folder has a DRLHP budget beside full CLRVis
std::string H2Table(const std::vector<ExperimentData>& experiments);

}  // namespace clrvis::cli
