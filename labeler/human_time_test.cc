// The human-time model without a browser: the operator sequences of each operation (KLM
// constants summed by hand), the driver's JSON checked field by field, and the plan of a
// ranking on a map of well separated blobs.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "labeler/human_time_model.h"
#include "labeler/human_time_plan.h"

namespace clrvis {
namespace {

TEST(HumanTimeModelTest, EachOperationIsItsOperatorSequence) {
  KlmConstants k;
  std::vector<PageOperation> ops(4);
  ops[0].kind = PageOperation::Kind::kHover;
  ops[1].kind = PageOperation::Kind::kClick;
  ops[2].kind = PageOperation::Kind::kStroke;
  ops[2].steering_id = 12;
  ops[2].length_px = 300;
  ops[2].remove = true;
  ops[3].kind = PageOperation::Kind::kType;
  ops[3].keys = 6;
  const HumanTime t = ModelHumanTime(ops, 3, k);
  EXPECT_EQ(t.hovers, 1);
  EXPECT_EQ(t.clicks, 1);
  EXPECT_EQ(t.strokes, 1);
  EXPECT_EQ(t.remove_strokes, 1);
  EXPECT_EQ(t.keys, 7);  // Shift for the stroke and six typed
  // M (map) + PM + MPBB + MPKBSB + HMK*6H + 3M
  const double m = 1.35, p = 1.10, b = 0.10, key = 0.28, h = 0.40;
  EXPECT_NEAR(t.mental, m * (1 + 1 + 1 + 1 + 1 + 3), 1e-12);
  EXPECT_NEAR(t.pointing, 3 * p, 1e-12);
  EXPECT_NEAR(t.buttons, 4 * b, 1e-12);
  EXPECT_NEAR(t.keystrokes, 7 * key, 1e-12);
  EXPECT_NEAR(t.homing, 2 * h, 1e-12);
  EXPECT_NEAR(t.steering, 0.1 * 12, 1e-12);
  EXPECT_NEAR(t.Total(), t.mental + t.pointing + t.buttons + t.keystrokes + t.homing + t.steering,
              1e-12);
  EXPECT_DOUBLE_EQ(t.stroke_px, 300);
  KlmConstants faster = k;
  faster.steering_b = 0.05;
  EXPECT_NEAR(t.Total() - ModelHumanTime(ops, 3, faster).Total(), 0.6, 1e-12);
}

TEST(HumanTimeModelTest, TheDriversOperationsAreReadAndChecked) {
  const std::string good = R"({"operations": [
    {"op": "hover", "id": "7", "shown": "7", "distance": 120.5},
    {"op": "click", "target": "#submit", "distance": 40, "width": 30},
    {"op": "stroke", "mode": "remove", "distance": 3, "length": 250, "steering_id": 9.5},
    {"op": "type", "text": "2 1", "keys": 4}], "message": "submitted"})";
  auto ops = OperationsFromJson(good, "r.json");
  ASSERT_TRUE(ops.ok()) << ops.status().ToString();
  ASSERT_EQ(ops->size(), 4u);
  EXPECT_EQ((*ops)[0].kind, PageOperation::Kind::kHover);
  EXPECT_DOUBLE_EQ((*ops)[0].distance_px, 120.5);
  EXPECT_EQ((*ops)[1].kind, PageOperation::Kind::kClick);
  EXPECT_EQ((*ops)[2].kind, PageOperation::Kind::kStroke);
  EXPECT_TRUE((*ops)[2].remove);
  EXPECT_DOUBLE_EQ((*ops)[2].steering_id, 9.5);
  EXPECT_EQ((*ops)[3].keys, 4);

  const std::vector<std::pair<std::string, std::string>> bad = {
      {"not json", "not JSON"},
      {R"({"ops": []})", "\"operations\" array"},
      {R"({"operations": [{"op": "wave"}]})", "unknown op \"wave\""},
      {R"({"operations": [{"op": "hover"}]})", "operation 0: \"distance\" must be a number"},
      {R"({"operations": [{"op": "hover", "distance": -1}]})", "\"distance\" out of range"},
      {R"({"operations": [{"op": "stroke", "distance": 1, "length": 1, "steering_id": 1,
           "mode": "paint"}]})",
       "\"mode\""},
      {R"({"operations": [{"op": "type", "keys": 2.5}]})", "\"keys\" must be whole"},
      {R"({"operations": [{"op": "type", "keys": 1e9}]})", "\"keys\" out of range"},
  };
  for (const auto& [text, reason] : bad) {
    auto r = OperationsFromJson(text, "r.json");
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.status().message().find("r.json"), std::string::npos) << r.status().ToString();
    EXPECT_NE(r.status().message().find(reason), std::string::npos) << r.status().ToString();
  }
  KlmConstants k;
  EXPECT_TRUE(k.Validate().ok());
  k.mental = std::nan("");
  EXPECT_FALSE(k.Validate().ok());
}

// Six blobs of 30 states on a circle, reward rising with the blob.
std::vector<MapPoint> Blobs() {
  std::vector<MapPoint> points;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int g = 0; g < 6; ++g) {
    for (int k = 0; k < 30; ++k) {
      MapPoint p;
      p.state_id = (uint64_t{1} << 60) + 100 * g + k;
      p.x = 50 * std::cos(g * M_PI / 3) + n(rng);
      p.y = 50 * std::sin(g * M_PI / 3) + n(rng);
      p.oracle_reward = g + 0.01 * n(rng);
      points.push_back(p);
    }
  }
  return points;
}

// A comparison: a look at each frame (M) and the answer's click (M P B B)
TEST(HumanTimeModelTest, AComparisonIsTwoLooksAndAClick) {
  auto ops = OperationsFromJson(
      R"({"operations":[{"op":"look"},{"op":"look"},{"op":"click","distance":120}]})", "r.json");
  ASSERT_TRUE(ops.ok()) << ops.status().ToString();
  const KlmConstants k;
  auto t = ModelComparisonTime(*ops, k);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->looks, 2);
  EXPECT_EQ(t->clicks, 1);
  EXPECT_DOUBLE_EQ(t->pointer_px, 120);
  EXPECT_DOUBLE_EQ(t->Total(), 3 * k.mental + k.point + 2 * k.button);
  EXPECT_NEAR(t->Total(), 5.35, 1e-12);
  // a ranking's operations are not a comparison's
  auto hover = OperationsFromJson(R"({"operations":[{"op":"hover","distance":1}]})", "r.json");
  EXPECT_FALSE(ModelComparisonTime(*hover, k).ok());
}

TEST(HumanTimePlanTest, TheSimulatedHumansRankingWithSurveyAndInspectHovers) {
  const std::vector<MapPoint> points = Blobs();
  SimulatedHumanConfig config;
  config.num_clusters = 6;
  config.ranked_clusters = 3;
  auto plan = PlanRanking(points, config, 2);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  // the same clusters as the simulated human's own ranking
  auto ranking = SimulatedHumanRanking(points, config, 0, "x");
  ASSERT_TRUE(ranking.ok());
  EXPECT_EQ(plan->clusters, ranking->clusters);
  ASSERT_EQ(plan->clusters.size(), 3u);
  // one survey hover per Ward cluster, each in a different blob
  ASSERT_EQ(plan->survey.size(), 6u);
  std::set<uint64_t> blobs;
  for (uint64_t id : plan->survey) blobs.insert((id - (uint64_t{1} << 60)) / 100);
  EXPECT_EQ(blobs.size(), 6u);
  // two more states of each ranked cluster, members of it and not the surveyed one
  ASSERT_EQ(plan->inspect.size(), 3u);
  for (size_t c = 0; c < 3; ++c) {
    ASSERT_EQ(plan->inspect[c].size(), 2u);
    const std::set<uint64_t> members(plan->clusters[c].begin(), plan->clusters[c].end());
    for (uint64_t id : plan->inspect[c]) {
      EXPECT_TRUE(members.count(id));
      EXPECT_EQ(std::count(plan->survey.begin(), plan->survey.end(), id), 0);
    }
    EXPECT_NE(plan->inspect[c][0], plan->inspect[c][1]);
  }
  // a pure function; ids as strings in the driver's JSON
  auto again = PlanRanking(points, config, 2);
  EXPECT_EQ(PlanJson(*plan), PlanJson(*again));
  const auto j = nlohmann::json::parse(PlanJson(*plan));
  EXPECT_EQ(j["clusters"][0][0], std::to_string(plan->clusters[0][0]));
  EXPECT_EQ(j["survey"].size(), 6u);
  EXPECT_EQ(j["inspect"][2].size(), 2u);
  EXPECT_FALSE(PlanRanking(points, config, -1).ok());
}

}  // namespace
}  // namespace clrvis
