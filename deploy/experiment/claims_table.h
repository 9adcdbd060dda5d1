// The paper's claims, each measured on the folders that test it and given a verdict by a fixed
// rule, so results/README.md's summary is generated as its tables are:
//   - H1 per env (a folder named after its env, the short-term comparison, and ENV-modelled,
//     the same with a comparison charged by the human-time model): CLRVis better than DRLHP at
//     equal human time. The paper: better on Reacher and HalfCheetah, even on Swimmer.
//     Reproduced where the paper's answer holds at 95% (better: the paired interval over the
//     grid above 0 and the paired test of the finals below 0.05; even: neither ahead so);
//   - H2 per long-term folder (DRLHP budgets over the run): DRLHP given more human time ends
//     similar or better. Reproduced when its largest budget is not worse at 95%;
//   - the speed-up to DRLHP's optimum per long-term folder (the paper: 3345 s against 1330 s on
//     Reacher, 2.5x; 12489 s against 1800 s on HalfCheetah, 7x): reproduced when CLRVis is
//     faster at 95% (the interval over seeds above 1) and the interval holds the paper's factor;
//     partly when faster at 95% by another factor, or faster in the mean only; not when CLRVis is
//     not faster in the mean (or never gets there);
//   - the t-SNE progression per short-term folder with maps (the paper's Figure 5: the states'
//     reward rises, most of it by round 4; states of similar reward come together):
//     reproduced when the reward has risen by round 4 and the gap ratio fallen by the last
//     round, both at 95%; partly when one of them.
// "" when no folder tests a claim.
#pragma once

#include <string>
#include <vector>

#include "deploy/experiment/experiment_data.h"

namespace clrvis::cli {

std::string ClaimsTable(const std::vector<ExperimentData>& experiments);

}  // namespace clrvis::cli
