// The maps CLRVis's labeler saw, as numbers: for every CLRVis job (each ablation and each M of
// a break-even sweep its own method) and round, the map's states (RUN/maps/round_NNN.csv: x, y,
// oracle_reward), their mean oracle reward, and the neighbour reward gap and its ratio
// (embedder/map_quality.h). The paper's t-SNE progression claim, seed by seed: the states'
// reward rises and states of similar reward come closer on the map as feedback goes on.
//   maps.csv   method, env, seed, round, states, mean_oracle_reward, neighbour_gap, gap_ratio
// `clrvis experiment` writes it beside results.csv; `clrvis tables` reads it back, every field
// checked. Plain values and files; no DDS.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/status.h"
#include "deploy/experiment/experiment_plan.h"
#include "deploy/experiment/experiment_report.h"

namespace clrvis::cli {

struct MapRow {
  ExperimentMethod method;
  int seed = 0, round = 0, states = 0;
  double mean_oracle_reward = NAN, neighbour_gap = NAN, gap_ratio = NAN;
};

// The maps of the finished CLRVis jobs among `jobs`, by job then round. A malformed map is
// reported on stderr and left out; a round without a map is skipped.
std::vector<MapRow> ReadMapRows(const std::vector<JobSpec>& jobs);

Status WriteMaps(const std::string& dir, const std::string& env, const std::vector<MapRow>& rows);

// DIR/maps.csv back (an empty list when the folder has none, as folders from before it do),
// every row of `env` (results.csv's; "": of the first row's); the error names the file, line
// and field.
StatusOr<std::vector<MapRow>> ReadMapsCsv(const std::string& dir, std::string env);

// The report's table: `method`'s maps by round, means over its seeds; first_seed_ratio from
// `first_seed`'s.
std::map<int, MapGapPoint> MapGapsOf(const std::vector<MapRow>& rows,
                                     const ExperimentMethod& method, int first_seed);

}  // namespace clrvis::cli
