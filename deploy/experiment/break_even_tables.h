// The tables of results/README.md made from the break-even sweeps (break_even.h): each folder's
// break-even seconds of a ranking per M (its break_even.csv), DRLHP's final return at each
// budget B of comparisons a round (its results.csv), and the choice of M by the rule of
// docs/experiment.md (the M with the largest P(modelled < break-even) summed over the folders
// that ran the same seeds; a tie to the smaller M). "" when no folder is a break-even sweep.
#pragma once

#include <string>
#include <vector>

#include "deploy/experiment/experiment_data.h"

namespace clrvis::cli {

std::string BreakEvenTable(const std::vector<ExperimentData>& experiments);
std::string DrlhpBudgetsTable(const std::vector<ExperimentData>& experiments);
std::string MRuleTable(const std::vector<ExperimentData>& experiments);

}  // namespace clrvis::cli
