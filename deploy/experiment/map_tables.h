// The tables of results/README.md made from the folders' maps.csv (experiment_maps.h): the
// t-SNE progression (a folder whose one CLRVis method is full CLRVis: its maps' states' mean
// oracle reward and gap ratio at rounds 0, 4, 8 and the last, each seed's change from its round
// 0 paired) and the maps of CLRVis's variants (each ablation or noise level against full CLRVis
// at its last round, paired). "" when no folder has such maps.
#pragma once

#include <string>
#include <vector>

#include "deploy/experiment/experiment_data.h"

namespace clrvis::cli {

std::string ProgressionTable(const std::vector<ExperimentData>& experiments);
std::string VariantMapsTable(const std::vector<ExperimentData>& experiments);

}  // namespace clrvis::cli
