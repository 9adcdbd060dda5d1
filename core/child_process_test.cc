// ChildProcess: a real child's exit code or signal, its output in the log file, its working
// folder and extra environment, and no child left behind by the destructor.
#include "core/child_process.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace clrvis {
namespace {

using namespace std::chrono_literals;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ChildProcessTest, ReportsTheExitAndWritesTheLog) {
  const std::string log = ::testing::TempDir() + "/child_" + std::to_string(getpid()) + ".log";
  std::remove(log.c_str());
  ChildOptions o;
  o.argv = {"/bin/sh", "-c", "echo \"$GREETING from $(pwd)\"; echo oops >&2; exit 3"};
  o.log_file = log;
  o.cwd = "/tmp";
  o.extra_env = {"GREETING=hello"};
  auto child = ChildProcess::Start(o);
  ASSERT_TRUE(child.ok()) << child.status().ToString();
  EXPECT_EQ(child->Wait(10s), std::optional<int>(3));
  EXPECT_FALSE(child->running());
  EXPECT_EQ(child->Poll(), std::optional<int>(3));  // stays
  EXPECT_EQ(Read(log), "hello from /tmp\noops\n");
  EXPECT_EQ(DescribeExit(3), "exit code 3");
}

TEST(ChildProcessTest, ASignalledChildAndTheDestructorKillsWhatRuns) {
  ChildOptions o;
  o.argv = {"/bin/sleep", "30"};
  auto child = ChildProcess::Start(o);
  ASSERT_TRUE(child.ok());
  EXPECT_FALSE(child->Poll().has_value());
  EXPECT_FALSE(child->Wait(50ms).has_value());
  child->Signal(SIGTERM);
  EXPECT_EQ(child->Wait(10s), std::optional<int>(128 + SIGTERM));
  EXPECT_NE(DescribeExit(128 + SIGKILL).find("killed by signal 9"), std::string::npos);

  pid_t pid = 0;
  {
    auto sleeper = ChildProcess::Start(o);
    ASSERT_TRUE(sleeper.ok());
    pid = sleeper->pid();
    ASSERT_EQ(::kill(pid, 0), 0);
  }
  EXPECT_NE(::kill(pid, 0), 0);  // killed and reaped
}

TEST(ChildProcessTest, BadStartsAreErrors) {
  EXPECT_FALSE(ChildProcess::Start(ChildOptions{}).ok());
  ChildOptions o;
  o.argv = {"/bin/true"};
  o.log_file = "/nonexistent/dir/log";
  EXPECT_EQ(ChildProcess::Start(o).status().code(), StatusCode::kIoError);
  o.log_file.clear();
  o.argv = {"/nonexistent/program"};
  auto child = ChildProcess::Start(o);
  ASSERT_TRUE(child.ok());
  EXPECT_EQ(child->Wait(10s), std::optional<int>(127));  // exec failed in the child
}

}  // namespace
}  // namespace clrvis
