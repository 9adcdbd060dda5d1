#include "labeler/drlhp.h"

#include <gtest/gtest.h>

#include <numeric>

namespace clrvis {
namespace {

std::vector<LabeledState> States(int n) {
  std::vector<LabeledState> s;
  for (int i = 0; i < n; ++i) s.push_back({static_cast<uint64_t>(100 + i), 0.1 * i});
  return s;
}

// noise-free: every label agrees with the oracle, 3 s each
TEST(DrlhpTest, NoiseFreeLabelsFollowTheOracle) {
  std::mt19937_64 rng(1);
  auto set = DrlhpLabel(States(50), 400, {}, 3.0, 2, "drlhp-0", &rng);
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  ASSERT_EQ(set->pairs.size(), 400u);
  EXPECT_DOUBLE_EQ(set->human_seconds, 1200.0);
  EXPECT_TRUE(set->Validate().ok());
  for (const auto& p : set->pairs) {
    ASSERT_NE(p.first, p.second);
    EXPECT_EQ(p.preference, p.first > p.second ? 1.f : 0.f);  // reward grows with the id
  }
}

// By disagreement: the members agree on the states 0..29 and dispute 30..49, so every pair asked
// has a state of the disputed ones; labels still from the oracle, and the same draws repeat
TEST(DrlhpTest, DisagreementAsksTheMostDisputedPairs) {
  const std::vector<LabeledState> states = States(50);
  std::vector<std::vector<float>> predicted(3, std::vector<float>(50));
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 50; ++i) {
      predicted[k][i] = i < 30 ? 0.1f * i : (k == 1 ? 5.f : -5.f) * static_cast<float>(i - 29);
    }
  }
  std::mt19937_64 rng(4);
  auto set = DrlhpLabelByDisagreement(states, predicted, 20, 10, {}, 3.0, 1, "drlhp-0", &rng);
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  ASSERT_EQ(set->pairs.size(), 20u);
  EXPECT_DOUBLE_EQ(set->human_seconds, 60.0);
  for (const auto& p : set->pairs) {
    EXPECT_TRUE(p.first >= 130 || p.second >= 130) << p.first << " " << p.second;
    EXPECT_EQ(p.preference, p.first > p.second ? 1.f : 0.f);
  }
  std::mt19937_64 again(4);
  auto repeat = DrlhpLabelByDisagreement(states, predicted, 20, 10, {}, 3.0, 1, "drlhp-0", &again);
  ASSERT_TRUE(repeat.ok());
  for (size_t k = 0; k < 20; ++k) EXPECT_EQ(repeat->pairs[k].first, set->pairs[k].first);
  // uniform draws ask mostly about the undisputed 30 of 50
  std::mt19937_64 uniform_rng(4);
  auto uniform = DrlhpLabel(states, 200, {}, 3.0, 1, "drlhp-0", &uniform_rng);
  int undisputed = 0;
  for (const auto& p : uniform->pairs) undisputed += p.first < 130 && p.second < 130;
  EXPECT_GT(undisputed, 40);
  // one member, or rewards of the wrong count, or no candidates: refused
  EXPECT_FALSE(DrlhpLabelByDisagreement(states, {predicted[0]}, 5, 10, {}, 3, 1, "d", &rng).ok());
  EXPECT_FALSE(
      DrlhpLabelByDisagreement(states, {predicted[0], {1.f}}, 5, 10, {}, 3, 1, "d", &rng).ok());
  EXPECT_FALSE(DrlhpLabelByDisagreement(states, predicted, 5, 0, {}, 3, 1, "d", &rng).ok());
}

TEST(DrlhpTest, NoisyTeacherOptions) {
  std::mt19937_64 rng(2);
  TeacherConfig mistakes;
  mistakes.mistake_probability = 0.2;
  auto set = DrlhpLabel(States(50), 20000, mistakes, 3.0, 0, "d", &rng);
  ASSERT_TRUE(set.ok());
  int wrong = 0;
  for (const auto& p : set->pairs) wrong += p.preference != (p.first > p.second ? 1.f : 0.f);
  EXPECT_NEAR(wrong / 20000.0, 0.2, 0.015);

  TeacherConfig equal;
  equal.equal_threshold = 0.25;  // ids within 2 of each other are "equal"
  set = DrlhpLabel(States(50), 5000, equal, 3.0, 0, "d", &rng);
  for (const auto& p : set->pairs) {
    const bool close = (p.first > p.second ? p.first - p.second : p.second - p.first) <= 2;
    EXPECT_EQ(p.preference == 0.5f, close);
  }

  TeacherConfig bt;
  bt.beta = 1.0;
  set = DrlhpLabel({{1, 0.0}, {2, 1.0}}, 20000, bt, 3.0, 0, "d", &rng);
  double first_better = 0, n = 0;
  for (const auto& p : set->pairs) {
    if (p.first == 2) {
      first_better += p.preference;
      ++n;
    }
  }
  EXPECT_NEAR(first_better / n, 1.0 / (1.0 + std::exp(-1.0)), 0.02);

  mistakes.mistake_probability = 0.7;
  EXPECT_FALSE(DrlhpLabel(States(5), 10, mistakes, 3.0, 0, "d", &rng).ok());
  EXPECT_FALSE(DrlhpLabel(States(1), 10, {}, 3.0, 0, "d", &rng).ok());
}

// 25% first, then hyperbolically fewer per round, summing exactly to the budget
TEST(DrlhpTest, ScheduleSumsToTheBudget) {
  for (int64_t total : {1, 7, 100, 999, 12345}) {
    for (int rounds : {0, 1, 4, 20}) {
      DrlhpScheduleConfig c;
      c.total = total;
      c.rounds = rounds;
      auto counts = DrlhpSchedule(c);
      ASSERT_TRUE(counts.ok());
      ASSERT_EQ(counts->size(), static_cast<size_t>(rounds) + 1);
      EXPECT_EQ(std::accumulate(counts->begin(), counts->end(), int64_t{0}), total)
          << total << " " << rounds;
      if (rounds > 0) {
        EXPECT_EQ((*counts)[0], std::llround(0.25 * total));
      }
    }
  }
  DrlhpScheduleConfig c;
  c.total = 10000;
  c.rounds = 10;
  auto counts = *DrlhpSchedule(c);
  for (int k = 2; k <= 10; ++k) EXPECT_LE(counts[k], counts[k - 1]);
  // w_1 / w_10 = (10 * 250k + 2e6) / (250k + 2e6) = 2
  EXPECT_NEAR(static_cast<double>(counts[1]) / counts[10], 2.0, 0.01);
  c.initial_fraction = 1.5;
  EXPECT_FALSE(DrlhpSchedule(c).ok());
}

TEST(DrlhpTest, EqualHumanTime) {
  EXPECT_EQ(EqualTimeComparisons(45.0, 3.0), 15);
  EXPECT_EQ(EqualTimeComparisons(46.0, 3.0), 15);
  EXPECT_EQ(EqualTimeComparisons(0.0, 3.0), 0);
}

}  // namespace
}  // namespace clrvis
