// The reward models' agreement with the oracle, from results.csv's heldout_agreement columns
// (learner metrics.csv: the fraction of a round's state pairs a method's reward model orders as
// the oracle reward does, measured before it is refitted on the round, so on states it was not
// trained on; 0.5 is chance): per folder, CLRVis (at each M of a break-even sweep; not its
// ablations or noise levels) and each DRLHP, each seed's mean over its
// rounds 1.., then the mean ± s.e. over seeds, of all pairs and of the pairs in the top quarter
// by oracle reward; a DRLHP's top quarter against CLRVis's, paired by seed. Why a method ends
// where it does: whether its reward model still orders the best states.
#pragma once

#include <string>
#include <vector>

#include "deploy/experiment/experiment_data.h"
#include "deploy/experiment/table_cells.h"

namespace clrvis::cli {

struct Agreement {
  ExperimentMethod method;
  std::vector<int> seeds;        // in order
  std::vector<double> all, top;  // by seed: the mean over its rounds with a measure
};

// CLRVis (at each M) and the DRLHPs of `e` with any agreement measured, in the methods' order
std::vector<Agreement> AgreementsOf(const ExperimentData& e);

// "" without any folder that measured one
std::string AgreementTable(const std::vector<ExperimentData>& experiments);

}  // namespace clrvis::cli
