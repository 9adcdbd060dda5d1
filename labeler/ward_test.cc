// Ward clustering against scipy / scikit-learn on committed fixed data
// (tests/data/make_ward_fixture.py), and the simulated human's cluster picker on hand-made maps.
#include "labeler/ward.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <random>
#include <set>

#include "labeler/simulated_human.h"

namespace clrvis {
namespace {

std::vector<std::vector<double>> ReadRows(const std::string& name) {
  std::ifstream in(std::string(CLRVIS_SOURCE_DIR) + "/tests/data/" + name);
  EXPECT_TRUE(in.good()) << name;
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(WardTest, MergeHeightsAndLabelsMatchScipyAndSklearn) {
  const auto rows = ReadRows("ward_points.csv");
  ASSERT_EQ(rows.size(), 300u);
  Eigen::MatrixXd points(300, 2);
  for (int i = 0; i < 300; ++i) points.row(i) << rows[i][0], rows[i][1];
  auto merges = WardLinkage(points);
  ASSERT_TRUE(merges.ok());
  const auto heights = ReadRows("ward_heights.csv");
  ASSERT_EQ(merges->size(), heights.size());
  for (size_t m = 0; m < heights.size(); ++m) {
    EXPECT_NEAR((*merges)[m].height, heights[m][0], 1e-9 * std::max(1.0, heights[m][0])) << m;
  }
  EXPECT_EQ(merges->back().size, 300);
  // the 12-cluster partition equals sklearn's up to the numbering of the labels
  const std::vector<int> ours = CutTree(*merges, 300, 12);
  const auto theirs = ReadRows("ward_labels_12.csv");
  std::map<int, int> to_theirs, to_ours;
  for (int i = 0; i < 300; ++i) {
    const int t = static_cast<int>(theirs[i][0]);
    auto [a, fresh_a] = to_theirs.emplace(ours[i], t);
    auto [b, fresh_b] = to_ours.emplace(t, ours[i]);
    EXPECT_EQ(a->second, t) << "point " << i;
    EXPECT_EQ(b->second, ours[i]) << "point " << i;
  }
  EXPECT_EQ(to_theirs.size(), 12u);
}

TEST(WardTest, BadInput) {
  EXPECT_FALSE(WardLinkage(Eigen::MatrixXd(1, 2)).ok());
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(3, 2);
  nan(1, 1) = std::nan("");
  EXPECT_FALSE(WardLinkage(nan).ok());
}

// six tight, well-separated groups on a line with rewards 0..5; one tiny group, one noisy one
std::vector<MapPoint> HandMadeMap(std::vector<ClusterSummary>* clusters) {
  std::vector<MapPoint> points;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> jitter(0.0, 0.1);
  auto group = [&](double x, int count, double reward, double reward_noise) {
    ClusterSummary c;
    double sum = 0, sum2 = 0;
    for (int k = 0; k < count; ++k) {
      const double r = reward + (k % 2 ? reward_noise : -reward_noise);
      c.members.push_back(static_cast<int>(points.size()));
      points.push_back({points.size() + 100, x + jitter(rng), jitter(rng), r});
      sum += r;
      sum2 += r * r;
    }
    c.mean = sum / count;
    c.variance = sum2 / count - c.mean * c.mean;
    clusters->push_back(c);
  };
  for (int g = 0; g < 6; ++g) group(10.0 * g, 20, g, 0.05);
  group(100, 3, 9.0, 0.0);   // too small: dropped
  group(120, 20, 2.5, 2.0);  // variance 4 >> others' 0.0025: dropped
  return points;
}

TEST(SimulatedHumanTest, PicksEquallySpacedClustersAndRanksThem) {
  std::vector<ClusterSummary> clusters;
  const auto points = HandMadeMap(&clusters);
  SimulatedHumanConfig config;
  config.ranked_clusters = 3;  // targets 0, 2.5, 5 -> groups 0, 2 (or 3), 5
  auto r = PickAndRank(points, clusters, config, 4, "sim");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->clusters.size(), 3u);
  EXPECT_EQ(r->round, 4u);
  EXPECT_EQ(r->labeler_kind, "simulated");
  EXPECT_DOUBLE_EQ(r->human_seconds, 45.0);
  auto group_of = [&](const std::vector<uint64_t>& ids) {
    return static_cast<int>((ids[0] - 100) / 20);
  };
  EXPECT_EQ(group_of(r->clusters[0]), 0);  // lowest reward first
  EXPECT_TRUE(group_of(r->clusters[1]) == 2 || group_of(r->clusters[1]) == 3);
  EXPECT_EQ(group_of(r->clusters[2]), 5);
  for (const auto& c : r->clusters) EXPECT_EQ(c.size(), 20u);  // never the tiny or noisy group

  config.ranked_clusters = 6;  // all six calm groups, in reward order
  r = PickAndRank(points, clusters, config, 4, "sim");
  ASSERT_TRUE(r.ok());
  for (int k = 0; k < 6; ++k) EXPECT_EQ(group_of(r->clusters[k]), k);
}

TEST(SimulatedHumanTest, FullPipelineOnTheMap) {
  std::vector<ClusterSummary> unused;
  const auto points = HandMadeMap(&unused);
  SimulatedHumanConfig config;
  config.num_clusters = 8;
  config.ranked_clusters = 4;
  auto r = SimulatedHumanRanking(points, config, 1, "sim");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->clusters.size(), 4u);
  EXPECT_TRUE(r->Validate().ok());
  // Ward recovers the groups: each ranked cluster is one whole group
  for (const auto& c : r->clusters) {
    std::set<uint64_t> groups;
    for (uint64_t id : c) groups.insert((id - 100) / 20);
    EXPECT_EQ(groups.size(), 1u);
  }
}

// A noisy simulated human (issue 38): `mix` exchanges that share of the smaller of two
// neighbouring clusters between them, `swap` swaps neighbours of the order; the same seed and
// round err the same, another seed otherwise; no noise is the paper's ranking.
TEST(SimulatedHumanTest, ANoisyHumanErrsAsItsNoiseSaysFromItsOwnStream) {
  std::vector<ClusterSummary> clusters;
  const auto points = HandMadeMap(&clusters);
  SimulatedHumanConfig config;
  config.ranked_clusters = 6;
  const ClusterRanking clean = PickAndRank(points, clusters, config, 4, "sim").value();
  auto group_of = [](uint64_t id) { return static_cast<int>((id - 100) / 20); };

  ClusterRanking mixed = clean;
  AddNoise({/*mix=*/0.25, /*swap=*/0}, 7, &mixed);
  ASSERT_TRUE(mixed.Validate().ok()) << mixed.Validate().ToString();
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(mixed.clusters[k].size(), 20u);
    std::map<int, int> from;  // group -> states of it in ranked cluster k
    for (uint64_t id : mixed.clusters[k]) ++from[group_of(id)];
    // 5 states (a quarter of 20) with each neighbour, the rest its own
    const int neighbours = (k > 0) + (k < 5);
    EXPECT_EQ(from[k], 20 - 5 * neighbours) << k;
    if (k > 0) EXPECT_EQ(from[k - 1], 5) << k;
    if (k < 5) EXPECT_EQ(from[k + 1], 5) << k;
  }
  ClusterRanking again = clean;
  AddNoise({0.25, 0}, 7, &again);
  EXPECT_EQ(again.clusters, mixed.clusters);  // the same stream
  ClusterRanking other = clean;
  AddNoise({0.25, 0}, 8, &other);
  EXPECT_NE(other.clusters, mixed.clusters);

  ClusterRanking swapped = clean;
  AddNoise({0, /*swap=*/1}, 7, &swapped);  // every pair in turn: the lowest bubbles to the top
  std::vector<int> order;
  for (const auto& c : swapped.clusters) order.push_back(group_of(c[0]));
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 4, 5, 0}));
  int swaps = 0;  // at p = 0.3, about 30% of the 5 pairs over many rounds
  for (uint32_t round = 0; round < 400; ++round) {
    ClusterRanking r = clean;
    r.round = round;
    AddNoise({0, 0.3}, 7, &r);
    for (int k = 0; k < 6; ++k) swaps += group_of(r.clusters[k][0]) != k;
  }
  EXPECT_GT(swaps, 400 * 5 * 0.3);  // each swap moves two clusters
  ClusterRanking none = clean;
  AddNoise({}, 7, &none);
  EXPECT_EQ(none.clusters, clean.clusters);

  config.noise.mix = 0.6;
  EXPECT_EQ(config.Validate("c.yaml").code(), StatusCode::kInvalidArgument);
  EXPECT_NE(config.Validate("c.yaml").message().find("simulated_human.noise.mix"),
            std::string::npos);
}

TEST(SimulatedHumanTest, TooFewUsableClustersIsAnError) {
  std::vector<MapPoint> points;
  for (int i = 0; i < 30; ++i) points.push_back({static_cast<uint64_t>(i), i * 0.01, 0, 1.0});
  SimulatedHumanConfig config;
  config.num_clusters = 3;
  config.ranked_clusters = 2;
  config.min_cluster_size = 25;  // no cluster is that big
  EXPECT_EQ(SimulatedHumanRanking(points, config, 0, "s").status().code(),
            StatusCode::kFailedPrecondition);
  config.ranked_clusters = 1;
  EXPECT_EQ(SimulatedHumanRanking(points, config, 0, "s").status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace clrvis
