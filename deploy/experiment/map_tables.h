// The tables of results/README.md made from the folders' maps.csv (experiment_maps.h): the
// t-SNE progression (a folder whose one CLRVis method is full CLRVis: its maps' states' mean
// oracle reward and gap ratio at rounds 0, 4, 8 and the last, each seed's change from its round
// 0 paired) and the maps of CLRVis's variants (each ablation or noise level against full CLRVis
// at its last round, paired). "" when no folder has such maps.
#pragma once

#include <string>
#include <vector>

#include "deploy/experiment/experiment_data.h"
#include "deploy/experiment/table_cells.h"

namespace clrvis::cli {

// The t-SNE progression of a folder whose only CLRVis method with maps is full CLRVis: each
// seed's map at `round` against its round 0 (reward: the states' mean oracle reward, gap: the
// gap ratio); empty values when it has no such maps. last: the last round a seed has a map of (-1
// without).
struct MapProgress {
  PairedValues reward, gap;
  int last = -1;
};
MapProgress ProgressAt(const ExperimentData& e, int round);

std::string ProgressionTable(const std::vector<ExperimentData>& experiments);
std::string VariantMapsTable(const std::vector<ExperimentData>& experiments);

}  // namespace clrvis::cli
