#include "labeler/simulated_human.h"

#include <algorithm>
#include <cmath>

#include "core/random.h"
#include "core/yaml_fields.h"
#include "labeler/ward.h"

namespace clrvis {

Status SimulatedHumanConfig::Validate(const std::string& file) const {
  if (num_clusters < 2) return FieldError(file, "simulated_human.num_clusters", "at least 2");
  if (ranked_clusters < 2 || ranked_clusters > num_clusters) {
    return FieldError(file, "simulated_human.ranked_clusters", "2..num_clusters");
  }
  if (min_cluster_size < 1) {
    return FieldError(file, "simulated_human.min_cluster_size", "a positive size");
  }
  if (!(max_variance_ratio > 0)) {
    return FieldError(file, "simulated_human.max_variance_ratio", "a positive ratio");
  }
  if (!(seconds_per_ranking >= 0)) {
    return FieldError(file, "simulated_human.seconds_per_ranking", "seconds >= 0");
  }
  if (!(noise.mix >= 0 && noise.mix <= 0.5)) {
    return FieldError(file, "simulated_human.noise.mix", "a share from 0 to 0.5");
  }
  if (!(noise.swap >= 0 && noise.swap <= 1)) {
    return FieldError(file, "simulated_human.noise.swap", "a probability from 0 to 1");
  }
  return Status::Ok();
}

void ReadFields(YamlFields* f, LabelerNoise* out) {
  f->Read("mix", &out->mix);
  f->Read("swap", &out->swap);
}

void ReadFields(YamlFields* f, SimulatedHumanConfig* out) {
  f->Read("num_clusters", &out->num_clusters);
  f->Read("ranked_clusters", &out->ranked_clusters);
  f->Read("min_cluster_size", &out->min_cluster_size);
  f->Read("max_variance_ratio", &out->max_variance_ratio);
  f->Read("seconds_per_ranking", &out->seconds_per_ranking);
  ReadSection(f, "noise", &out->noise);
}

StatusOr<std::vector<ClusterSummary>> ClusterMap(const std::vector<MapPoint>& points,
                                                 int num_clusters) {
  const int n = static_cast<int>(points.size());
  Eigen::MatrixXd xy(n, 2);
  for (int i = 0; i < n; ++i) xy.row(i) << points[i].x, points[i].y;
  CLRVIS_ASSIGN_OR_RETURN(std::vector<WardMerge> merges, WardLinkage(xy));
  const std::vector<int> labels = CutTree(merges, n, num_clusters);
  const int k = *std::max_element(labels.begin(), labels.end()) + 1;
  std::vector<ClusterSummary> clusters(k);
  for (int i = 0; i < n; ++i) clusters[labels[i]].members.push_back(i);
  for (auto& c : clusters) {
    double sum = 0, sum2 = 0;
    for (int i : c.members) {
      sum += points[i].oracle_reward;
      sum2 += points[i].oracle_reward * points[i].oracle_reward;
    }
    const double m = static_cast<double>(c.members.size());
    c.mean = sum / m;
    c.variance = std::max(0.0, sum2 / m - c.mean * c.mean);
  }
  return clusters;
}

StatusOr<ClusterRanking> PickAndRank(const std::vector<MapPoint>& points,
                                     const std::vector<ClusterSummary>& clusters,
                                     const SimulatedHumanConfig& config, uint32_t round,
                                     const std::string& labeler_id) {
  CLRVIS_RETURN_IF_ERROR(config.Validate("simulated human config"));
  // step 2: size filter, then variance filter relative to the median of what is left
  std::vector<int> kept;
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (static_cast<int>(clusters[c].members.size()) >= config.min_cluster_size) {
      kept.push_back(static_cast<int>(c));
    }
  }
  if (!kept.empty()) {
    std::vector<double> variances;
    for (int c : kept) variances.push_back(clusters[c].variance);
    std::nth_element(variances.begin(), variances.begin() + variances.size() / 2, variances.end());
    const double median = variances[variances.size() / 2];
    std::vector<int> calm;
    for (int c : kept) {
      if (clusters[c].variance <= config.max_variance_ratio * median) calm.push_back(c);
    }
    kept = calm;
  }
  if (static_cast<int>(kept.size()) < 2) {
    return FailedPrecondition("only " + std::to_string(kept.size()) +
                              " cluster(s) pass the size and variance filters; a ranking needs 2");
  }
  // step 3: equally spaced targets from the lowest to the highest mean
  double lo = clusters[kept[0]].mean, hi = lo;
  for (int c : kept) {
    lo = std::min(lo, clusters[c].mean);
    hi = std::max(hi, clusters[c].mean);
  }
  const int m = std::min<int>(config.ranked_clusters, static_cast<int>(kept.size()));
  std::vector<int> picked;
  for (int t = 0; t < m; ++t) {
    const double target = lo + (hi - lo) * t / (m - 1);
    int best = -1;
    double best_gap = 0;
    for (int c : kept) {
      if (std::find(picked.begin(), picked.end(), c) != picked.end()) continue;
      const double gap = std::abs(clusters[c].mean - target);
      if (best < 0 || gap < best_gap) {
        best = c;
        best_gap = gap;
      }
    }
    picked.push_back(best);
  }
  // step 4: rank by mean oracle reward, lowest first
  std::stable_sort(picked.begin(), picked.end(),
                   [&](int a, int b) { return clusters[a].mean < clusters[b].mean; });
  ClusterRanking ranking;
  ranking.round = round;
  ranking.labeler_id = labeler_id;
  ranking.labeler_kind = "simulated";
  ranking.human_seconds = config.seconds_per_ranking;
  for (int c : picked) {
    std::vector<uint64_t> ids;
    for (int i : clusters[c].members) ids.push_back(points[i].state_id);
    ranking.clusters.push_back(std::move(ids));
  }
  CLRVIS_RETURN_IF_ERROR(ranking.Validate());
  return ranking;
}

void AddNoise(const LabelerNoise& noise, uint64_t seed, ClusterRanking* ranking) {
  if (noise.none()) return;
  StreamRng rng(SeedOf(seed, "labeler-noise", {ranking->round}));
  const auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<std::vector<uint64_t>>& c = ranking->clusters;
  // states in the wrong cluster: each neighbouring pair exchanges the share `mix` of the smaller
  // one's states, each cluster's drawn at random from its own (a shuffle of it: the first go to
  // the neighbour below, the next to the one above)
  if (noise.mix > 0) {
    const std::vector<std::vector<uint64_t>> was = c;
    std::vector<size_t> k(c.size(), 0);  // exchanged between i and i + 1
    for (size_t i = 0; i + 1 < c.size(); ++i) {
      k[i] = static_cast<size_t>(noise.mix *
                                 static_cast<double>(std::min(was[i].size(), was[i + 1].size())));
    }
    for (std::vector<uint64_t>& cluster : c) cluster.clear();
    for (size_t i = 0; i < was.size(); ++i) {
      std::vector<uint64_t> own = was[i];
      for (size_t n = own.size(); n > 1; --n) std::swap(own[n - 1], own[rng() % n]);
      size_t at = 0;
      const auto give = [&](size_t to, size_t count) {
        c[to].insert(c[to].end(), own.begin() + static_cast<std::ptrdiff_t>(at),
                     own.begin() + static_cast<std::ptrdiff_t>(at + count));
        at += count;
      };
      if (i > 0) give(i - 1, k[i - 1]);
      if (i + 1 < was.size()) give(i + 1, k[i]);
      give(i, own.size() - at);
    }
    for (std::vector<uint64_t>& cluster : c) std::sort(cluster.begin(), cluster.end());
  }
  // a wrong order: each neighbouring pair swapped with probability `swap`, from the lowest
  for (size_t i = 0; i + 1 < c.size(); ++i) {
    if (uniform() < noise.swap) std::swap(c[i], c[i + 1]);
  }
}

StatusOr<ClusterRanking> SimulatedHumanRanking(const std::vector<MapPoint>& points,
                                               const SimulatedHumanConfig& config, uint32_t round,
                                               const std::string& labeler_id, uint64_t seed) {
  CLRVIS_RETURN_IF_ERROR(config.Validate("simulated human config"));
  CLRVIS_ASSIGN_OR_RETURN(std::vector<ClusterSummary> clusters,
                          ClusterMap(points, config.num_clusters));
  CLRVIS_ASSIGN_OR_RETURN(ClusterRanking ranking,
                          PickAndRank(points, clusters, config, round, labeler_id));
  AddNoise(config.noise, seed, &ranking);
  CLRVIS_RETURN_IF_ERROR(ranking.Validate());
  return ranking;
}

}  // namespace clrvis
