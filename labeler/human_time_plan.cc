#include "labeler/human_time_plan.h"

#include <limits>
#include <nlohmann/json.hpp>
#include <unordered_map>

namespace clrvis {
namespace {

double Distance2(const MapPoint& a, const MapPoint& b) {
  return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

// The member nearest the members' centroid (ties: the first).
int Central(const std::vector<MapPoint>& points, const std::vector<int>& members) {
  MapPoint c;
  for (int i : members) {
    c.x += points[i].x / members.size();
    c.y += points[i].y / members.size();
  }
  int best = members.front();
  for (int i : members) {
    if (Distance2(points[i], c) < Distance2(points[best], c)) best = i;
  }
  return best;
}

// `count` members after `first`, each the one farthest from those chosen (ties: the first).
std::vector<int> Spread(const std::vector<MapPoint>& points, const std::vector<int>& members,
                        int first, int count) {
  std::vector<double> gap(members.size(), std::numeric_limits<double>::infinity());
  std::vector<int> out;
  int last = first;
  for (int n = 0; n < count && n + 1 < static_cast<int>(members.size()); ++n) {
    int best = -1;
    for (size_t k = 0; k < members.size(); ++k) {
      gap[k] = std::min(gap[k], Distance2(points[members[k]], points[last]));
      if (gap[k] > 0 && (best < 0 || gap[k] > gap[best])) best = static_cast<int>(k);
    }
    if (best < 0) break;  // every member coincides with one chosen
    last = members[best];
    gap[best] = 0;
    out.push_back(last);
  }
  return out;
}

}  // namespace

StatusOr<RankingPlan> PlanRanking(const std::vector<MapPoint>& points,
                                  const SimulatedHumanConfig& config, int inspect_per_cluster) {
  CLRVIS_RETURN_IF_ERROR(config.Validate("simulated human config"));
  if (inspect_per_cluster < 0 || inspect_per_cluster > 100) {
    return InvalidArgument("inspect_per_cluster must be in [0, 100]");
  }
  CLRVIS_ASSIGN_OR_RETURN(std::vector<ClusterSummary> clusters,
                          ClusterMap(points, config.num_clusters));
  CLRVIS_ASSIGN_OR_RETURN(ClusterRanking ranking,
                          PickAndRank(points, clusters, config, 0, "human-time"));
  RankingPlan plan;
  plan.clusters = ranking.clusters;
  std::unordered_map<uint64_t, int> cluster_of;  // state id -> Ward cluster
  std::vector<int> central(clusters.size());
  for (size_t c = 0; c < clusters.size(); ++c) {
    for (int i : clusters[c].members) cluster_of[points[i].state_id] = static_cast<int>(c);
    central[c] = Central(points, clusters[c].members);
    plan.survey.push_back(points[central[c]].state_id);
  }
  for (const auto& ranked : ranking.clusters) {
    const int c = cluster_of.at(ranked.front());
    std::vector<uint64_t> ids;
    for (int i : Spread(points, clusters[c].members, central[c], inspect_per_cluster)) {
      ids.push_back(points[i].state_id);
    }
    plan.inspect.push_back(std::move(ids));
  }
  return plan;
}

std::string PlanJson(const RankingPlan& plan) {
  auto strings = [](const std::vector<uint64_t>& ids) {
    nlohmann::json a = nlohmann::json::array();
    for (uint64_t id : ids) a.push_back(std::to_string(id));
    return a;
  };
  nlohmann::json clusters = nlohmann::json::array(), inspect = nlohmann::json::array();
  for (const auto& c : plan.clusters) clusters.push_back(strings(c));
  for (const auto& c : plan.inspect) inspect.push_back(strings(c));
  return nlohmann::json{
      {"clusters", clusters}, {"survey", strings(plan.survey)}, {"inspect", inspect}}
      .dump();
}

}  // namespace clrvis
