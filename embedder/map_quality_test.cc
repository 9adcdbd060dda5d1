#include "embedder/map_quality.h"

#include <gtest/gtest.h>

#include <random>

namespace clrvis {
namespace {

TEST(MapQualityTest, AMapOrderedByRewardHasASmallGapAndAShuffledOneAboutOne) {
  // 400 states on a line ordered by reward: neighbours differ by little
  const int n = 400;
  Eigen::MatrixXd xy(n, 2);
  std::vector<double> reward(n);
  for (int i = 0; i < n; ++i) {
    xy(i, 0) = i;
    xy(i, 1) = 0;
    reward[i] = 0.01 * i;
  }
  const MapRewardGap ordered = NeighbourRewardGap(xy, reward, 10);
  // all pairs of 0, 0.01, ... 3.99: mean |i - j| = (n + 1) / 3 steps
  EXPECT_NEAR(ordered.all_pairs, 0.01 * (n + 1) / 3.0, 1e-9);
  EXPECT_LT(ordered.ratio, 0.05);
  // the same positions with the rewards shuffled: no structure
  std::mt19937_64 rng(4);
  std::shuffle(reward.begin(), reward.end(), rng);
  const MapRewardGap shuffled = NeighbourRewardGap(xy, reward, 10);
  EXPECT_NEAR(shuffled.ratio, 1.0, 0.1);
  EXPECT_DOUBLE_EQ(shuffled.all_pairs, ordered.all_pairs);  // the same rewards
  // a hand-made one: 3 points, k = 1
  Eigen::MatrixXd three(3, 2);
  three << 0, 0, 1, 0, 5, 0;
  const MapRewardGap small = NeighbourRewardGap(three, {0.0, 1.0, 4.0}, 1);
  // nearest: 0 -> 1 (gap 1), 1 -> 0 (1), 2 -> 1 (3); pairs 1, 4, 3
  EXPECT_DOUBLE_EQ(small.neighbours, 5.0 / 3);
  EXPECT_DOUBLE_EQ(small.all_pairs, 8.0 / 3);
  EXPECT_DOUBLE_EQ(small.ratio, 5.0 / 8);
  EXPECT_TRUE(std::isnan(NeighbourRewardGap(three, {0.0, 1.0}, 1).neighbours));
  EXPECT_TRUE(std::isnan(NeighbourRewardGap(three, {0.0, 1.0, 4.0}, 3).neighbours));
}

}  // namespace
}  // namespace clrvis
