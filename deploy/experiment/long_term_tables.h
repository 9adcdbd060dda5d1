// The paper's H2 from the long-term folders (DRLHP given a total of comparisons over the run, on
// its own schedule, beside CLRVis run longer): "in high human-time regimes DRLHP eventually
// recovers similar or better rewards than CLRVis". A row per DRLHP budget: its human seconds,
// its final return against CLRVis's final, the difference paired by seed with its bootstrap
// interval and the one-sided paired p that DRLHP is above, and whether DRLHP ends better, worse
// or indistinguishable at 95%. "" when no folder has a DRLHP budget beside full CLRVis.
#pragma once

#include <string>
#include <vector>

#include "deploy/experiment/experiment_data.h"

namespace clrvis::cli {

std::string H2Table(const std::vector<ExperimentData>& experiments);

}  // namespace clrvis::cli
