// The comparison log: answers back as written (with both observations), a torn last line left
// out, any other bad line named by file and line; the round's comparisons made of its answers.
#include "core/comparison_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace clrvis {
namespace {

PairAnswer Answer(uint32_t round, int index, PairChoice choice, double seconds) {
  PairAnswer a;
  a.round = round;
  a.index = index;
  a.first = 10 + 2 * static_cast<uint64_t>(index);
  a.second = a.first + 1;
  a.choice = choice;
  a.seconds = seconds;
  a.states[a.first] = {0.1f * index, 1e-7f};
  a.states[a.second] = {-0.3f, 2.5f};
  return a;
}

TEST(ComparisonLogTest, AnswersComeBackAndMakeTheRoundsComparisons) {
  const std::string path = ::testing::TempDir() + "/comparisons_" + std::to_string(getpid());
  unlink(path.c_str());
  {
    auto log = std::move(ComparisonLogWriter::Open(path, "reacher")).value();
    ASSERT_TRUE(log->Append("human-0", Answer(1, 0, PairChoice::kLeft, 2.5)).ok());
    ASSERT_TRUE(log->Append("human-0", Answer(2, 0, PairChoice::kRight, 1.5)).ok());
    ASSERT_TRUE(log->Append("human-0", Answer(2, 1, PairChoice::kSkip, 4)).ok());
    ASSERT_TRUE(log->Append("human-0", Answer(2, 2, PairChoice::kEqual, 3)).ok());
    PairAnswer missing = Answer(2, 3, PairChoice::kLeft, 1);
    missing.states.erase(missing.second);
    EXPECT_FALSE(log->Append("human-0", missing).ok());  // nothing written
  }
  std::ofstream(path, std::ios::app) << "{\"round\":2,\"ind";  // torn: never acknowledged
  auto answers = LoggedAnswersOf(path, 2);
  ASSERT_TRUE(answers.ok()) << answers.status().ToString();
  ASSERT_EQ(answers->size(), 3u);
  EXPECT_EQ((*answers)[0].choice, PairChoice::kRight);
  EXPECT_EQ((*answers)[0].line, 2);
  EXPECT_EQ((*answers)[0].env, "reacher");  // the writer's
  EXPECT_EQ((*answers)[2].states.at(14), (std::vector<float>{0.2f, 1e-7f}));
  const ComparisonSet set = ComparisonsOf(2, "human-0", *answers);
  ASSERT_EQ(set.pairs.size(), 2u);  // the skip left out
  EXPECT_EQ(set.pairs[0].first, 10u);
  EXPECT_EQ(set.pairs[0].preference, 0.f);
  EXPECT_EQ(set.pairs[1].preference, 0.5f);
  EXPECT_DOUBLE_EQ(set.human_seconds, 8.5);  // the skipped pair's seconds too
  EXPECT_EQ(LoggedAnswersOf(path + ".none", 2).status().code(), StatusCode::kNotFound);
  unlink(path.c_str());
}

TEST(ComparisonLogTest, ABadLineIsNamedByFileAndLine) {
  const std::string path = ::testing::TempDir() + "/bad_comparisons_" + std::to_string(getpid());
  const std::string good =
      R"({"round":1,"index":0,"first":3,"second":4,"choice":"left","seconds":1,)"
      R"("states":[[3,[1]],[4,[2]]]})";
  const struct {
    std::string line, expected;
  } cases[] = {
      {"not json", "not a JSON object"},
      {R"({"round":1,"index":0,"first":3,"second":3,"choice":"left","seconds":1,"states":[]})",
       "a pair compares two states"},
      {R"({"round":1,"index":0,"first":3,"second":4,"choice":"up","seconds":1,"states":[]})",
       "choice must be"},
      {R"({"round":1,"index":0,"first":3,"second":4,"choice":"left","seconds":-1,"states":[]})",
       "seconds must be"},
      {R"({"round":1,"index":0,"first":3,"second":4,"choice":"left","seconds":1,)"
       R"("states":[[3,[1]]]})",
       "states must hold the pair's two states"},
      {R"({"round":1,"env":7,"index":0,"first":3,"second":4,"choice":"left","seconds":1,)"
       R"("states":[[3,[1]],[4,[2]]]})",
       "env must be a string"},
  };
  for (const auto& c : cases) {
    std::ofstream(path) << good << "\n" << c.line << "\n";
    const Status s = ReadComparisonLog(path).status();
    EXPECT_NE(s.message().find(path + ":2: " + c.expected), std::string::npos) << s.ToString();
  }
  unlink(path.c_str());
}

}  // namespace
}  // namespace clrvis
