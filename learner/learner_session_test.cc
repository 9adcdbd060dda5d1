// The learner's session file: sessions count up from 1 and tag what they publish above all
// that earlier sessions published; the wall seconds carry over; a foreign file is refused.
#include "learner/learner_session.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace clrvis {
namespace {

TEST(LearnerSessionTest, SessionsCountUpAndTheirTagsOrderAcrossThem) {
  const std::string path = ::testing::TempDir() + "/session_" + std::to_string(getpid());
  std::remove(path.c_str());
  auto first = BeginLearnerSession(path);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_EQ(first->number, 1u);
  EXPECT_EQ(first->wall_before_s, 0);
  ASSERT_TRUE(RecordLearnerWall(path, *first, 42.5).ok());
  auto second = BeginLearnerSession(path);
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->number, 2u);
  EXPECT_EQ(second->wall_before_s, 42.5);
  // the first publication of a later session is newer than any of an earlier one
  EXPECT_GT(second->Tag(1), first->Tag(0xffffffffu));
  EXPECT_EQ(BeginLearnerSession(path)->number, 3u);
}

TEST(LearnerSessionTest, AFileThatIsNotASessionIsRefusedNamingIt) {
  const std::string path = ::testing::TempDir() + "/session_bad_" + std::to_string(getpid());
  for (const char* text : {"", "session x\nwall_s 1\n", "session 2\nwall_s -1\n",
                           "wall_s 1\nsession 2\n", "session 0\nwall_s 1\n"}) {
    std::ofstream(path) << text;
    const auto s = BeginLearnerSession(path);
    ASSERT_FALSE(s.ok()) << text;
    EXPECT_NE(s.status().message().find(path), std::string::npos) << s.status().ToString();
  }
}

}  // namespace
}  // namespace clrvis
