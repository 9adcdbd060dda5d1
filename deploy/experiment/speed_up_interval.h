// How sure is a speed-up? The speed-up in human time to DRLHP's best mean return (SpeedUpAt in
// experiment_report.h: DRLHP's first variant there, its seconds over CLRVis's) computed again
// on the experiment's seeds resampled with replacement, each seed drawn with all its methods'
// runs (they share its env seed and initial policy), the target itself re-estimated on each
// resample as the paper's "DRLHP's optimum" would be. A resample in which CLRVis never reaches
// the target counts as a speed-up of 0. Pure function of the rows, the same bits every time.
#pragma once

#include <cstdint>
#include <vector>

#include "deploy/experiment/experiment_report.h"
#include "deploy/experiment/experiment_stats.h"

namespace clrvis::cli {

struct SpeedUpInterval {
  BootstrapInterval ratio;   // estimate: the speed-up on the seeds as they are (0: CLRVis never)
  double share_reached = 0;  // of the resamples, those in which CLRVis reaches the target
};

// invalid (ratio.valid false) without CLRVis and a DRLHP variant on at least 2 seeds
SpeedUpInterval BootstrapSpeedUp(const std::vector<Row>& rows, int resamples = 1000,
                                 double alpha = 0.05, uint64_t seed = 1);

}  // namespace clrvis::cli
