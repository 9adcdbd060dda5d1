// A person's comparisons: each answer logged before anything else, the round's set made once its
// last pair is answered, a restarted labeler showing the round again starting from the log (and
// a round answered in full complete at once), a log of other pairs refused.
#include "labeler/person_comparisons.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace clrvis {
namespace {

class PersonComparisonsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    log_ = ::testing::TempDir() + "/person_comparisons_" + std::to_string(getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    unlink(log_.c_str());
  }
  void TearDown() override { unlink(log_.c_str()); }
  std::unique_ptr<PersonComparisons> Open() {
    return std::move(PersonComparisons::Open(log_, "reacher", "human-0")).value();
  }
  PairAnswer Answer(int index, PairChoice choice) const {
    PairAnswer a;
    a.round = 2;
    a.index = index;
    a.first = pairs_[static_cast<size_t>(index)].first;
    a.second = pairs_[static_cast<size_t>(index)].second;
    a.choice = choice;
    a.seconds = 1.5;
    a.states[a.first] = {1.f};
    a.states[a.second] = {2.f};
    return a;
  }
  std::string log_;
  const std::vector<std::pair<uint64_t, uint64_t>> pairs_ = {{10, 11}, {12, 13}, {14, 10}};
};

TEST_F(PersonComparisonsTest, TheRoundsSetIsMadeOnceItsLastPairIsAnswered) {
  auto person = Open();
  auto shown = person->Show(2, pairs_);
  ASSERT_TRUE(shown.ok()) << shown.status().ToString();
  EXPECT_TRUE(shown->answered.empty());
  EXPECT_FALSE(shown->complete);
  auto first = person->Take(Answer(1, PairChoice::kRight));
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_FALSE(first->has_value());
  EXPECT_EQ(LoggedAnswersOf(log_, 2)->size(), 1u);                // logged at once
  EXPECT_FALSE(person->Take(Answer(1, PairChoice::kLeft)).ok());  // answered
  PairAnswer other = Answer(0, PairChoice::kLeft);
  other.second = 99;  // not the pair on the page
  EXPECT_FALSE(person->Take(other).ok());
  ASSERT_TRUE(person->Take(Answer(0, PairChoice::kSkip)).ok());
  auto last = person->Take(Answer(2, PairChoice::kLeft));
  ASSERT_TRUE(last.ok());
  ASSERT_TRUE(last->has_value());
  const ComparisonSet& set = **last;
  EXPECT_EQ(set.round, 2u);
  ASSERT_EQ(set.pairs.size(), 2u);  // the skip left out
  EXPECT_EQ(set.pairs[0].first, 12u);
  EXPECT_EQ(set.pairs[0].preference, 0.f);
  EXPECT_EQ(set.pairs[1].first, 14u);
  EXPECT_DOUBLE_EQ(set.human_seconds, 4.5);
  EXPECT_EQ(person->answers_logged(), 3u);
  EXPECT_EQ(person->completed_round(), 2);
}

TEST_F(PersonComparisonsTest, ARestartedLabelerStartsFromTheLog) {
  {
    auto person = Open();
    ASSERT_TRUE(person->Show(2, pairs_).ok());
    ASSERT_TRUE(person->Take(Answer(2, PairChoice::kEqual)).ok());
  }
  auto again = Open();
  auto shown = again->Show(2, pairs_);
  ASSERT_TRUE(shown.ok()) << shown.status().ToString();
  EXPECT_EQ(shown->answered, (std::set<int>{2}));
  ASSERT_TRUE(again->Take(Answer(0, PairChoice::kLeft)).ok());
  auto last = again->Take(Answer(1, PairChoice::kLeft));
  ASSERT_TRUE(last.ok() && last->has_value());
  EXPECT_EQ((*last)->pairs.size(), 3u);  // the answer given before the restart too
  // once more: the round is complete at once, the same set
  auto third = Open();
  auto complete = third->Show(2, pairs_);
  ASSERT_TRUE(complete.ok());
  ASSERT_TRUE(complete->complete);
  EXPECT_EQ(complete->complete->pairs.size(), 3u);
  // another run's pairs against this log: refused, naming the line
  const Status other = third->Show(2, {{1, 2}, {3, 4}, {5, 6}}).status();
  EXPECT_NE(other.message().find(log_ + ":1: round 2's logged answer to pair 2"), std::string::npos)
      << other.ToString();
}

}  // namespace
}  // namespace clrvis
