// The record of an experiment's plan and its job folders, as plain files: the plan's digest
// follows its config and options (not its folder); plan.json reads back as written, and an
// edited or malformed one is refused by name; each line runs one job of the plan; a job's DONE
// says its seconds, host and build, and a build of other results is told apart; a finished job
// without its results is not complete; one runner at a time.
#include "deploy/experiment/plan_record.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "core/files.h"

namespace clrvis::cli {
namespace {

class PlanRecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    options_.out = ::testing::TempDir() + "/record_" + std::to_string(getpid()) + "_" +
                   ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + options_.out + " && mkdir -p " + options_.out).c_str());
    options_.config = options_.out + "/base.yaml";
    text_ = "env: {name: reacher, seed: 10}\nlearner: {rounds: 4, feedback_interval: 1024}\n";
    std::ofstream(options_.config) << text_;
    options_.seeds = 2;
    options_.oracle = false;
    base_ = *LoadRunConfig(options_.config);
    jobs_ = PlanJobs(options_, base_);
  }
  void TearDown() override {
    if (!HasFailure()) std::system(("rm -rf " + options_.out).c_str());
  }
  PlanRecord Record() const {
    return MakePlanRecord(options_, text_, base_, jobs_, "/usr/bin/clrvis");
  }
  ExperimentPlanOptions options_;
  std::string text_;
  RunConfig base_;
  std::vector<JobSpec> jobs_;
};

TEST_F(PlanRecordTest, TheDigestFollowsTheConfigAndOptionsNotTheFolder) {
  const std::string digest = PlanDigest(options_, text_);
  EXPECT_EQ(digest.size(), 64u);
  ExperimentPlanOptions elsewhere = options_;
  elsewhere.out = "/somewhere/else";
  elsewhere.config = "/another/path.yaml";
  EXPECT_EQ(PlanDigest(elsewhere, text_), digest);
  ExperimentPlanOptions more = options_;
  more.seeds = 3;
  EXPECT_NE(PlanDigest(more, text_), digest);
  EXPECT_NE(PlanDigest(options_, text_ + "# a comment\n"), digest);
}

TEST_F(PlanRecordTest, PlanJsonReadsBackAndAnEditedOneIsRefused) {
  const PlanRecord r = Record();
  ASSERT_TRUE(WritePlanRecord(options_.out, r).ok());
  EXPECT_EQ(ReadFileUpTo(options_.out + "/config.yaml", 1 << 20).value(), text_);
  auto back = ReadPlanRecord(options_.out);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->digest, r.digest);
  EXPECT_EQ(back->options.seeds, 2);
  EXPECT_FALSE(back->options.oracle);
  EXPECT_EQ(back->clrvis, "/usr/bin/clrvis");
  EXPECT_EQ(back->build.commit, r.build.commit);
  ASSERT_EQ(back->jobs.size(), 4u);
  EXPECT_EQ(back->jobs[0].name, "clrvis-s0");
  EXPECT_EQ(back->jobs[0].rounds, 4);
  EXPECT_EQ(back->jobs[0].env_steps, 4096);

  // its seeds changed by hand: the digest no longer fits
  std::string json = ReadFileUpTo(options_.out + "/plan.json", 1 << 20).value();
  json.replace(json.find("\"seeds\": 2"), 10, "\"seeds\": 3");
  std::ofstream(options_.out + "/plan.json") << json;
  auto edited = ReadPlanRecord(options_.out);
  ASSERT_FALSE(edited.ok());
  EXPECT_NE(edited.status().message().find("plan.json: field 'digest'"), std::string::npos)
      << edited.status().ToString();
  std::ofstream(options_.out + "/plan.json") << "{\"digest\": 7}";
  auto malformed = ReadPlanRecord(options_.out);
  ASSERT_FALSE(malformed.ok());
  EXPECT_NE(malformed.status().message().find("field 'digest': expected a string"),
            std::string::npos)
      << malformed.status().ToString();
  EXPECT_EQ(ReadPlanRecord(options_.out + "/none").status().code(), StatusCode::kNotFound);
}

TEST_F(PlanRecordTest, EachLineRunsOneJobOfThePlan) {
  const PlanRecord r = Record();
  const std::vector<std::string> lines = PlanLines("/shared/exp's", r);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[1], "'/usr/bin/clrvis' experiment --from '/shared/exp'\\''s' --plan-id " +
                          r.digest +
                          " --job drlhp-s0  # seed 0 · drlhp · 4 rounds, 4096 env steps");
}

TEST_F(PlanRecordTest, ADoneSaysItsBuildAndAnotherBuildsResultsAreToldApart) {
  const JobSpec& job = jobs_[0];
  EXPECT_FALSE(ReadDone(job).value().has_value());  // unfinished
  ASSERT_TRUE(MakeDirectories(job.dir).ok());
  std::ofstream(job.dir + "/DONE") << "12.5\n";  // a DONE of before the plans: no build
  EXPECT_EQ(ReadDone(job).status().code(), StatusCode::kDataLoss);
  const JobBuild here{"abc123", "gcc -O3 avx2", "crc1"};
  ASSERT_TRUE(MarkDone(job, {42, "node7", here}).ok());
  const auto done = ReadDone(job);
  ASSERT_TRUE(done.ok() && done->has_value()) << done.status().ToString();
  EXPECT_EQ((*done)->seconds, 42);
  EXPECT_EQ((*done)->host, "node7");
  EXPECT_TRUE((*done)->build.SameResultsAs(here));
  // another binary of the same clean commit and flavour computes the same; of a dirty commit,
  // or another commit or flavour, not
  EXPECT_TRUE(here.SameResultsAs({"abc123", "gcc -O3 avx2", "crc2"}));
  EXPECT_FALSE(here.SameResultsAs({"abc124", "gcc -O3 avx2", "crc1"}));
  EXPECT_FALSE(here.SameResultsAs({"abc123", "gcc -O3 sse2", "crc1"}));
  const JobBuild dirty{"abc123-dirty", "gcc -O3 avx2", "crc1"};
  EXPECT_TRUE(dirty.SameResultsAs(dirty));
  EXPECT_FALSE(dirty.SameResultsAs({"abc123-dirty", "gcc -O3 avx2", "crc2"}));
  // the report names what decides the results: the binary only for a dirty commit
  EXPECT_EQ(here.ResultsName(), "commit abc123, gcc -O3 avx2");
  EXPECT_EQ(dirty.ResultsName(), "commit abc123-dirty, gcc -O3 avx2, binary crc1");
}

TEST_F(PlanRecordTest, AFinishedJobWithoutItsResultsIsNotComplete) {
  const JobSpec& job = jobs_[0];
  const Status half = CheckJobComplete(job);
  ASSERT_FALSE(half.ok());
  EXPECT_NE(half.message().find("the finished job clrvis-s0 has no "), std::string::npos)
      << half.message();
  ASSERT_TRUE(MakeDirectories(job.run_dir()).ok());
  std::ofstream(job.run_dir() + "/metrics.csv") << "round\n";
  EXPECT_TRUE(CheckJobComplete(job).ok());
}

TEST_F(PlanRecordTest, OneRunnerOfAJobAtATime) {
  auto first = LockJob(jobs_[1]);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  auto second = LockJob(jobs_[1]);
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.status().message().find("job drlhp-s0 is being run already"), std::string::npos)
      << second.status().ToString();
  first->reset();
  EXPECT_TRUE(LockJob(jobs_[1]).ok());
}

}  // namespace
}  // namespace clrvis::cli
