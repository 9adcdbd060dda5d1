// JobScheduler with real processes: at most `parallel` jobs at a time, DONE for each job that
// exits 0 (and never run again), failed jobs kept failed, and an interruption that stops the
// running jobs.
#include "deploy/experiment/job_scheduler.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

namespace clrvis::cli {
namespace {

class JobSchedulerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/scheduler_" + std::to_string(getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + dir_ + " && mkdir -p " + dir_).c_str());
  }
  JobSpec Job(const std::string& name) {
    JobSpec j;
    j.name = name;
    j.dir = dir_ + "/" + name;
    return j;
  }
  std::string dir_;
};

// each job notes in a shared file when it starts and ends: never more than two at once
TEST_F(JobSchedulerTest, RunsAtMostParallelJobsAndMarksThemDone) {
  std::vector<JobSpec> jobs = {Job("a"), Job("b"), Job("c"), Job("d"), Job("e")};
  const std::string trace = dir_ + "/trace";
  JobScheduler scheduler(jobs, 2, [&](const JobSpec& j) -> StatusOr<std::vector<std::string>> {
    return std::vector<std::string>{"/bin/sh", "-c",
                                    "echo +" + j.name + " >> " + trace + "; sleep 0.3; echo -" +
                                        j.name + " >> " + trace +
                                        (j.name == "d" ? "; exit 5" : "")};
  });
  ASSERT_TRUE(scheduler.Run(nullptr, 1000).ok());
  EXPECT_EQ(scheduler.count(JobScheduler::State::kDone), 4);
  EXPECT_EQ(scheduler.count(JobScheduler::State::kFailed), 1);
  EXPECT_EQ(scheduler.state(3), JobScheduler::State::kFailed);
  std::ifstream in(trace);
  int running = 0, most = 0;
  for (std::string line; std::getline(in, line);) {
    running += line[0] == '+' ? 1 : -1;
    most = std::max(most, running);
  }
  EXPECT_EQ(most, 2);
  for (const char* done : {"a", "b", "c", "e"}) {
    EXPECT_TRUE(Job(done).finished()) << done;
  }
  EXPECT_FALSE(Job("d").finished());
  EXPECT_GT(scheduler.JobSeconds(), 4 * 0.3 - 0.01);

  // again: the done jobs are not run again, the failed one is
  int launched = 0;
  JobScheduler again(jobs, 2, [&](const JobSpec&) -> StatusOr<std::vector<std::string>> {
    ++launched;
    return std::vector<std::string>{"/bin/true"};
  });
  ASSERT_TRUE(again.Run(nullptr, 1000).ok());
  EXPECT_EQ(launched, 1);
  EXPECT_EQ(again.count(JobScheduler::State::kDone), 5);
}

TEST_F(JobSchedulerTest, AnInterruptionStopsTheRunningJobs) {
  std::atomic<bool> interrupted{false};
  JobScheduler scheduler({Job("long")}, 1,
                         [](const JobSpec&) -> StatusOr<std::vector<std::string>> {
                           return std::vector<std::string>{"/bin/sleep", "30"};
                         });
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    interrupted = true;
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(scheduler.Run(&interrupted, 1000).code(), StatusCode::kCancelled);
  stopper.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  EXPECT_FALSE(Job("long").finished());
}

TEST_F(JobSchedulerTest, ALaunchErrorStopsTheScheduler) {
  JobScheduler scheduler({Job("x")}, 1, [](const JobSpec&) -> StatusOr<std::vector<std::string>> {
    return InvalidArgument("no such job");
  });
  EXPECT_EQ(scheduler.Run(nullptr, 1000).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace clrvis::cli
