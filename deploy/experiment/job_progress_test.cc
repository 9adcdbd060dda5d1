// A job's progress from its run folder, and the experiment's ETA: from the running jobs'
// rates before any job has finished, never 0 s while one is unfinished, unknown while a
// method has neither a finished job nor progress.
#include "deploy/experiment/job_progress.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace clrvis::cli {
namespace {

TEST(JobProgressTest, ReadsRoundsAndTheLastCompleteCurveRow) {
  const std::string dir = ::testing::TempDir() + "/job_progress_" + std::to_string(getpid());
  std::system(("rm -rf " + dir + " && mkdir -p " + dir + "/run").c_str());
  JobSpec job;
  job.name = "clrvis-s0";
  job.method = ExperimentMethod::Clrvis();
  job.rounds = 8;
  job.dir = dir;
  EXPECT_EQ(ReadJobProgress(job, 250000).fraction(), 0.0);  // nothing written yet
  EXPECT_EQ(ReadJobProgress(job, 250000).Text(), "0/8 rounds, 0/2.0M steps");
  std::ofstream(dir + "/run/metrics.csv") << "round,x\n0,1\n1,2\n2,3\n3,4\n";
  std::ofstream curve(dir + "/run/curve.csv");
  curve << "update,env_steps,round\n";
  for (int u = 1; u <= 500; ++u) curve << u << "," << u * 2048 << ",0\n";
  curve << "501,10260";  // being written: not yet a row
  curve.close();
  const JobProgress p = ReadJobProgress(job, 250000);
  EXPECT_EQ(p.rounds_done, 4);
  EXPECT_EQ(p.env_steps, 500 * 2048);
  EXPECT_DOUBLE_EQ(p.fraction(), 500 * 2048 / 2e6);
  EXPECT_EQ(p.Text(), "4/8 rounds, 1.0M/2.0M steps");

  job.method = ExperimentMethod::Oracle();
  EXPECT_EQ(ReadJobProgress(job, 250000).Text(), "1.0M/2.0M steps");
  std::system(("rm -rf " + dir).c_str());
}

TEST(JobProgressTest, TheEtaComesFromRatesBeforeAnyJobFinished) {
  const ExperimentMethod clrvis = ExperimentMethod::Clrvis();
  const ExperimentMethod oracle = ExperimentMethod::Oracle();
  // two running CLRVis jobs, half done after 100 s: 100 s each left, 2 at a time -> 100 s;
  // a pending CLRVis job: 200 s more -> (200 + 200) / 2
  std::vector<RunningJob> running = {{clrvis, 100, 0, 0.5}, {clrvis, 100, 0, 0.5}};
  EXPECT_DOUBLE_EQ(*SecondsLeft(running, {}, {}, 2), 100);
  EXPECT_DOUBLE_EQ(*SecondsLeft(running, {clrvis}, {}, 2), 200);
  // a pending oracle job with no oracle progress anywhere: unknown, not 0
  EXPECT_FALSE(SecondsLeft(running, {oracle}, {}, 2).has_value());
  // ... known once an oracle job finished (300 s)
  EXPECT_DOUBLE_EQ(*SecondsLeft(running, {oracle}, {{oracle, 300}}, 2), 250);
  // a resumed job that started here at 40% and is at 60% after 100 s: 200 s left
  EXPECT_DOUBLE_EQ(*SecondsLeft({{clrvis, 100, 0.4, 0.6}}, {}, {}, 1), 200);
  // no progress yet (round 0 collecting): from the finished jobs' typical duration, else
  // unknown; never 0 s
  EXPECT_FALSE(SecondsLeft({{clrvis, 5, 0, 0}}, {}, {}, 1).has_value());
  EXPECT_DOUBLE_EQ(*SecondsLeft({{clrvis, 5, 0, 0}}, {}, {{clrvis, 400}}, 1), 400);
  EXPECT_GE(*SecondsLeft({{clrvis, 500, 0, 1.0}}, {}, {{clrvis, 400}}, 1), 1.0);
  EXPECT_EQ(*SecondsLeft({}, {}, {}, 1), 0.0);  // nothing left: the only 0
}

}  // namespace
}  // namespace clrvis::cli
