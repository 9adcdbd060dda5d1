// What the scripted person of the human-time model (labeler/human_time_model.h) is to do with
// one round's map: give the simulated human's ranking of it (labeler/simulated_human.h, with
// M = `ranked_clusters`), looking at the map the way a person must to find those clusters:
//   survey   one state of every Ward cluster of the map (the member nearest its centroid),
//            since a person has to look before they know which clusters differ in reward;
//   inspect  `inspect_per_cluster` more states of each cluster to rank, spread over it
//            (farthest-point order from the surveyed one), before lassoing it.
// The strokes themselves are planned in the page's geometry by the driver
// (labeler/web/tools/lasso_plan.mjs). Pure function of its inputs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "labeler/simulated_human.h"

namespace clrvis {

struct RankingPlan {
  std::vector<std::vector<uint64_t>> clusters;  // the ranking, lowest reward first
  std::vector<uint64_t> survey;
  std::vector<std::vector<uint64_t>> inspect;  // per ranked cluster
};

StatusOr<RankingPlan> PlanRanking(const std::vector<MapPoint>& points,
                                  const SimulatedHumanConfig& config, int inspect_per_cluster);

// The driver's PLAN.json (state ids as decimal strings: they exceed 2^53).
std::string PlanJson(const RankingPlan& plan);

}  // namespace clrvis
