// SimulatedHuman: the paper's model of a person ranking clusters on the map (section 4.1).
//   1. Ward agglomerative clustering of the 2-D map into `num_clusters` clusters;
//   2. drop clusters smaller than `min_cluster_size`, and clusters whose oracle-reward variance
//      exceeds `max_variance_ratio` times the median variance of the clusters left;
//   3. M = `ranked_clusters` target values equally spaced from the lowest to the highest
//      cluster mean; for each target, the closest-mean cluster not picked yet;
//   4. the picked clusters ranked by mean oracle reward (lowest first), charged
//      `seconds_per_ranking` of human time.
// The simulated human is noisy as the paper intends: a cluster's states do not all share its
// mean, so some implied comparisons are wrong. It can be made to err as a person might
// (`noise`, none by default): some states of each ranked cluster exchanged with its
// neighbour's in the order, then neighbouring clusters of the order swapped, drawn from the
// stream of the run's seed and the round (core/random.h). Pure function of its inputs.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "core/feedback.h"
#include "core/status.h"

namespace clrvis {

class YamlFields;

// A person's errors: `mix`, the share of the smaller of two neighbouring ranked clusters' states
// that they exchange (states put in the wrong cluster: 0 to 0.5); `swap`, the probability that
// two neighbouring clusters of the order are swapped (a wrong order: 0 to 1), each neighbouring
// pair in turn from the lowest.
struct LabelerNoise {
  double mix = 0;
  double swap = 0;
  bool none() const { return mix == 0 && swap == 0; }
};

struct SimulatedHumanConfig {
  int num_clusters = 30;          // Ward cut; paper silent (scikit-learn's n_clusters)
  int ranked_clusters = 6;        // M; paper silent
  int min_cluster_size = 10;      // "too small" (paper's filter, size ours)
  double max_variance_ratio = 3;  // "high variance relative to the others" (ratio ours)
  // Human seconds charged per ranking. The paper calibrated per environment from real
  // sessions but does not print the numbers; until `clrvis calibrate` replaces them with
  // measured ones, this is our estimate of hovering ~20 points and lassoing M clusters.
  double seconds_per_ranking = 45;
  LabelerNoise noise;  // none: the paper's simulated human
  Status Validate(const std::string& file) const;
};
void ReadFields(YamlFields* fields, SimulatedHumanConfig* out);

struct MapPoint {
  uint64_t state_id = 0;
  double x = 0, y = 0;
  double oracle_reward = 0;
};

struct ClusterSummary {
  std::vector<int> members;  // indices into the map's points
  double mean = 0, variance = 0;
};

// The clusters of the map after the Ward cut (step 1), with their reward statistics.
StatusOr<std::vector<ClusterSummary>> ClusterMap(const std::vector<MapPoint>& points,
                                                 int num_clusters);

// Steps 2-4 on given clusters: the ranking (state ids lowest-reward cluster first).
StatusOr<ClusterRanking> PickAndRank(const std::vector<MapPoint>& points,
                                     const std::vector<ClusterSummary>& clusters,
                                     const SimulatedHumanConfig& config, uint32_t round,
                                     const std::string& labeler_id);

// The ranking with the config's noise, drawn from the stream of `seed` and the ranking's round.
void AddNoise(const LabelerNoise& noise, uint64_t seed, ClusterRanking* ranking);

// All four steps, and the noise (with `seed`: the run's).
StatusOr<ClusterRanking> SimulatedHumanRanking(const std::vector<MapPoint>& points,
                                               const SimulatedHumanConfig& config, uint32_t round,
                                               const std::string& labeler_id, uint64_t seed = 0);

}  // namespace clrvis
