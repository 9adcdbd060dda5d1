#include "labeler/ranking_agreement.h"

#include <gtest/gtest.h>

#include <map>

namespace clrvis {
namespace {

TEST(RankingAgreementTest, CountsTheImpliedPairsTheOracleOrdersAlike) {
  const std::map<uint64_t, double> reward = {{1, 0.0}, {2, 1.0}, {3, 2.0}, {4, 2.0}, {5, -1.0}};
  const auto oracle = [&](uint64_t id) { return reward.at(id); };
  ClusterRanking r;
  r.clusters = {{1, 2}, {3, 4}};  // 4 pairs, all right
  EXPECT_DOUBLE_EQ(OracleAgreement(r, oracle).value(), 1.0);
  r.clusters = {{3, 4}, {1, 2}};  // all wrong
  EXPECT_DOUBLE_EQ(OracleAgreement(r, oracle).value(), 0.0);
  // {5, 3} < {4}: 5 < 4 right, 3 = 4 a tie (half); then {1} above both: 1 > 5 right, 1 < 3 and
  // 1 < 4 wrong: (1 + 0.5 + 1) / 5
  r.clusters = {{5, 3}, {4}, {1}};
  EXPECT_DOUBLE_EQ(OracleAgreement(r, oracle).value(), 2.5 / 5);
  EXPECT_EQ(r.NumImpliedComparisons(), 5);
  r.clusters = {{1, 2}};
  EXPECT_FALSE(OracleAgreement(r, oracle).ok());
}

}  // namespace
}  // namespace clrvis
