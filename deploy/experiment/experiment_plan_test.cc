// The plan of an experiment: its jobs per mode, each job's config (its seed and labeler), a
// finished job reused only with the config it ran, and the command that runs or resumes a job.
#include "deploy/experiment/experiment_plan.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "deploy/experiment/experiment_method.h"

namespace clrvis::cli {
namespace {

class ExperimentPlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    options_.out = ::testing::TempDir() + "/plan_" + std::to_string(getpid()) + "_" +
                   ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::system(("rm -rf " + options_.out + " && mkdir -p " + options_.out).c_str());
    options_.config = options_.out + "/base.yaml";
    std::ofstream(options_.config)
        << "env: {name: reacher, seed: 10}\nlearner: {rounds: 4, feedback_interval: 1024}\n"
           "labeler: {simulated_human: {seconds_per_ranking: 60}}\n";
    base_ = *LoadRunConfig(options_.config);
  }
  void TearDown() override {
    if (!HasFailure()) std::system(("rm -rf " + options_.out).c_str());
  }
  ExperimentPlanOptions options_;
  RunConfig base_;
};

TEST_F(ExperimentPlanTest, JobsPerSeedInMethodOrder) {
  options_.seeds = 2;
  std::vector<JobSpec> jobs = PlanJobs(options_, base_);
  ASSERT_EQ(jobs.size(), 6u);
  EXPECT_EQ(jobs[0].name, "clrvis-s0");
  EXPECT_EQ(jobs[1].name, "drlhp-s0");
  EXPECT_EQ(jobs[2].name, "oracle-s0");
  EXPECT_EQ(jobs[3].seed, 1);
  EXPECT_EQ(jobs[0].dir, options_.out + "/jobs/clrvis-s0");
  EXPECT_EQ(jobs[0].rounds, 4);

  options_.mode = ExperimentMode::kLong;
  options_.seeds = 1;
  options_.drlhp_totals = {3000, 1000};
  options_.clrvis_rounds = 9;
  options_.oracle = false;
  jobs = PlanJobs(options_, base_);
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].rounds, 9);
  EXPECT_EQ(jobs[1].name, "drlhp-3000-s0");
  EXPECT_EQ(jobs[1].method, ExperimentMethod::Drlhp(3000));
  EXPECT_EQ(jobs[1].rounds, 4);  // DRLHP keeps the config's rounds
  EXPECT_EQ(jobs[2].name, "drlhp-1000-s0");
}

// Held-out seeds: the jobs of seeds 100.. with their env seeds
TEST_F(ExperimentPlanTest, HeldOutSeedsStartAtTheFirstSeed) {
  options_.mode = ExperimentMode::kBreakEven;
  options_.seeds = 2;
  options_.first_seed = 100;
  options_.ranked_clusters = {8};
  options_.drlhp_per_round = {10};
  const std::vector<JobSpec> jobs = PlanJobs(options_, base_);
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[0].name, "clrvis-m8-s100");
  EXPECT_EQ(jobs[3].name, "drlhp-r10-s101");
  ASSERT_TRUE(WriteJobConfig(options_, base_, jobs[3]).ok());
  EXPECT_EQ(LoadRunConfig(jobs[3].dir + "/config.yaml")->env.seed, 10u + 101u);
}

TEST_F(ExperimentPlanTest, TheBreakEvenSweepRunsEachMAndEachBudget) {
  options_.mode = ExperimentMode::kBreakEven;
  options_.seeds = 2;
  options_.ranked_clusters = {4, 12};
  options_.drlhp_per_round = {10, 100};
  options_.ranking_seconds = {{4, 81.5}};  // modelled seconds of a 4-ranking; none for 12
  const std::vector<JobSpec> jobs = PlanJobs(options_, base_);
  ASSERT_EQ(jobs.size(), 8u);  // no oracle jobs
  EXPECT_EQ(jobs[0].name, "clrvis-m4-s0");
  EXPECT_EQ(jobs[1].name, "clrvis-m12-s0");
  EXPECT_EQ(jobs[2].name, "drlhp-r10-s0");
  EXPECT_EQ(jobs[3].name, "drlhp-r100-s0");
  EXPECT_EQ(jobs[4].seed, 1);
  for (const JobSpec& j : jobs) {
    auto parsed = ExperimentMethod::Parse(j.method.Name());
    ASSERT_TRUE(parsed.ok()) << j.method.Name();
    EXPECT_EQ(*parsed, j.method);
    ASSERT_TRUE(WriteJobConfig(options_, base_, j).ok()) << j.name;
  }
  const RunConfig m4 = *LoadRunConfig(jobs[0].dir + "/config.yaml");
  EXPECT_EQ(m4.labeler.kind, LabelerKind::kSimulated);
  EXPECT_EQ(m4.labeler.simulated_human.ranked_clusters, 4);
  EXPECT_DOUBLE_EQ(m4.labeler.simulated_human.seconds_per_ranking, 81.5);
  const RunConfig m12 = *LoadRunConfig(jobs[1].dir + "/config.yaml");
  EXPECT_EQ(m12.labeler.simulated_human.ranked_clusters, 12);
  EXPECT_DOUBLE_EQ(m12.labeler.simulated_human.seconds_per_ranking, 60);  // the config's
  // B comparisons a round whatever CLRVis's seconds: equal_time at B * 3 s
  const RunConfig b100 = *LoadRunConfig(jobs[3].dir + "/config.yaml");
  EXPECT_EQ(b100.labeler.kind, LabelerKind::kDrlhp);
  EXPECT_EQ(b100.labeler.drlhp.mode, DrlhpMode::kEqualTime);
  EXPECT_DOUBLE_EQ(b100.labeler.drlhp.clrvis_seconds_per_round, 300);
  EXPECT_TRUE(b100.reward_model.by_epochs());  // still trained per the paper's Table 1
  EXPECT_FALSE(ExperimentMethod::Parse("clrvis-m").ok());
  EXPECT_FALSE(ExperimentMethod::Parse("drlhp-rx").ok());
  EXPECT_FALSE(ExperimentMethod::Parse("clrvis-m0").ok());
}

TEST_F(ExperimentPlanTest, TheAblationsTakeOutOneDesignChoiceEachAtCLRVisTime) {
  options_.mode = ExperimentMode::kAblation;
  const std::vector<JobSpec> jobs = PlanJobs(options_, base_);
  std::vector<std::string> names;
  for (const JobSpec& j : jobs) {
    if (j.seed == 0) names.push_back(j.name);
    ASSERT_TRUE(WriteJobConfig(options_, base_, j).ok()) << j.name;
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"clrvis-s0", "clrvis-nomix-s0", "clrvis-contrastive-s0",
                                      "clrvis-reward-s0", "drlhp-s0"}));  // no oracle
  ASSERT_EQ(jobs.size(), 5u * options_.seeds);
  const RunConfig full = *LoadRunConfig(jobs[0].dir + "/config.yaml");
  const RunConfig nomix = *LoadRunConfig(jobs[1].dir + "/config.yaml");
  const RunConfig contrastive = *LoadRunConfig(jobs[2].dir + "/config.yaml");
  const RunConfig reward = *LoadRunConfig(jobs[3].dir + "/config.yaml");
  EXPECT_TRUE(full.learner.mixed_policy);
  EXPECT_TRUE(full.embedder.map.use_contrastive && full.embedder.map.use_reward);
  EXPECT_FALSE(nomix.learner.mixed_policy);
  EXPECT_TRUE(nomix.embedder.map.use_contrastive && nomix.embedder.map.use_reward);
  EXPECT_TRUE(contrastive.embedder.map.use_contrastive);
  EXPECT_FALSE(contrastive.embedder.map.use_reward);
  EXPECT_FALSE(reward.embedder.map.use_contrastive);
  EXPECT_TRUE(reward.embedder.map.use_reward);
  for (const RunConfig* c : {&nomix, &contrastive, &reward}) {  // the same human time
    EXPECT_EQ(c->learner.rounds, full.learner.rounds);
    EXPECT_EQ(c->labeler.simulated_human.seconds_per_ranking,
              full.labeler.simulated_human.seconds_per_ranking);
  }
  // the drlhp job is the short mode's: the same config, so a finished one is reused
  ExperimentPlanOptions short_term = options_;
  short_term.mode = ExperimentMode::kShort;
  EXPECT_TRUE(CheckFinishedJob(short_term, base_, jobs[4]).ok());
  EXPECT_TRUE(CheckFinishedJob(short_term, base_, jobs[0]).ok());
}

TEST_F(ExperimentPlanTest, TheNoiseSweepSetsTheSimulatedHumansNoiseOfItsKind) {
  options_.mode = ExperimentMode::kNoise;
  options_.seeds = 1;
  options_.noise_percent = {0, 10, 30};
  std::vector<JobSpec> jobs = PlanJobs(options_, base_);
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[0].name, "clrvis-s0");  // noise-free: the short mode's job
  EXPECT_EQ(jobs[1].name, "clrvis-n10-s0");
  EXPECT_EQ(jobs[2].name, "clrvis-n30-s0");
  EXPECT_EQ(jobs[3].name, "drlhp-s0");
  for (const JobSpec& j : jobs) ASSERT_TRUE(WriteJobConfig(options_, base_, j).ok()) << j.name;
  const RunConfig clean = *LoadRunConfig(jobs[0].dir + "/config.yaml");
  EXPECT_EQ(clean.labeler.simulated_human.noise.swap, 0);
  EXPECT_EQ(clean.labeler.simulated_human.noise.mix, 0);
  const RunConfig n30 = *LoadRunConfig(jobs[2].dir + "/config.yaml");
  EXPECT_DOUBLE_EQ(n30.labeler.simulated_human.noise.swap, 0.3);
  EXPECT_DOUBLE_EQ(n30.labeler.simulated_human.noise.mix, 0.3);
  options_.noise_kind = "swap";
  jobs = PlanJobs(options_, base_);
  ASSERT_TRUE(WriteJobConfig(options_, base_, jobs[1]).ok());
  const RunConfig swap = *LoadRunConfig(jobs[1].dir + "/config.yaml");
  EXPECT_DOUBLE_EQ(swap.labeler.simulated_human.noise.swap, 0.1);
  EXPECT_EQ(swap.labeler.simulated_human.noise.mix, 0);
}

// DRLHP at its strongest: queries by an ensemble's disagreement, a larger fit budget
TEST_F(ExperimentPlanTest, DrlhpsQuerySelectionAndFitBudgetGoIntoItsJobs) {
  options_.seeds = 1;
  options_.drlhp_selection = "disagreement";
  options_.drlhp_epochs_per_round = 20;
  const std::vector<JobSpec> jobs = PlanJobs(options_, base_);
  for (const JobSpec& j : jobs) {
    if (!j.method.takes_feedback()) continue;
    ASSERT_TRUE(WriteJobConfig(options_, base_, j).ok()) << j.name;
  }
  const RunConfig drlhp = *LoadRunConfig(jobs[1].dir + "/config.yaml");
  EXPECT_EQ(drlhp.labeler.drlhp.query_selection, QuerySelection::kDisagreement);
  EXPECT_EQ(drlhp.reward_model.ensemble, kDrlhpEnsemble);
  EXPECT_EQ(drlhp.reward_model.epochs_per_round, 20);
  const RunConfig clrvis = *LoadRunConfig(jobs[0].dir + "/config.yaml");  // CLRVis as it was
  EXPECT_EQ(clrvis.reward_model.ensemble, 1);
  EXPECT_EQ(clrvis.labeler.drlhp.query_selection, QuerySelection::kUniform);
  ExperimentPlanOptions paper = options_;
  paper.drlhp_selection = "uniform";
  paper.drlhp_epochs_per_round = 0;
  EXPECT_TRUE(CheckFinishedJob(paper, base_, jobs[0]).ok());   // CLRVis's job is reused
  EXPECT_FALSE(CheckFinishedJob(paper, base_, jobs[1]).ok());  // DRLHP's is another
}

// DRLHP charged the human-time model's seconds a comparison: its budget at equal time follows
TEST_F(ExperimentPlanTest, AModelledComparisonSecondsChargesAndBudgetsDrlhp) {
  options_.seeds = 1;
  options_.comparison_seconds = 5.35;
  const std::vector<JobSpec> jobs = PlanJobs(options_, base_);
  ASSERT_TRUE(WriteJobConfig(options_, base_, jobs[1]).ok());
  const RunConfig drlhp = *LoadRunConfig(jobs[1].dir + "/config.yaml");
  EXPECT_DOUBLE_EQ(drlhp.labeler.drlhp.seconds_per_comparison, 5.35);
  EXPECT_EQ(EqualTimeComparisons(drlhp.labeler.drlhp.clrvis_seconds_per_round,
                                 drlhp.labeler.drlhp.seconds_per_comparison),
            11);  // 60 s a round: 11 comparisons, not the 20 of 3 s each
  EXPECT_DOUBLE_EQ(SecondsPerComparison(options_, base_), 5.35);
  options_.comparison_seconds = 0;
  EXPECT_DOUBLE_EQ(SecondsPerComparison(options_, base_), 3.0);  // the config's, the paper's
}

TEST_F(ExperimentPlanTest, EachJobsConfigHasItsSeedAndLabeler) {
  options_.seeds = 2;
  const std::vector<JobSpec> jobs = PlanJobs(options_, base_);
  for (const JobSpec& j : {jobs[3], jobs[4]}) ASSERT_TRUE(WriteJobConfig(options_, base_, j).ok());
  const RunConfig clrvis = *LoadRunConfig(jobs[3].dir + "/config.yaml");
  EXPECT_EQ(clrvis.env.seed, 11u);
  EXPECT_EQ(clrvis.labeler.kind, LabelerKind::kSimulated);
  const RunConfig drlhp = *LoadRunConfig(jobs[4].dir + "/config.yaml");
  EXPECT_EQ(drlhp.labeler.kind, LabelerKind::kDrlhp);
  EXPECT_EQ(drlhp.labeler.drlhp.mode, DrlhpMode::kEqualTime);
  EXPECT_EQ(drlhp.labeler.drlhp.clrvis_seconds_per_round, 60);
  // DRLHP's reward model as the paper's Table 1 trains it, first on random-policy states;
  // CLRVis keeps the config's (Table 2) schedule and its policy's states
  EXPECT_TRUE(drlhp.reward_model.by_epochs());
  EXPECT_EQ(drlhp.reward_model.initial_epochs, 200);
  EXPECT_EQ(drlhp.reward_model.epochs_per_round, 2);
  EXPECT_EQ(drlhp.reward_model.batch_size, 50);
  EXPECT_DOUBLE_EQ(drlhp.reward_model.learning_rate, 3e-4);
  EXPECT_TRUE(drlhp.learner.random_first_round());
  EXPECT_FALSE(clrvis.reward_model.by_epochs());
  EXPECT_EQ(clrvis.reward_model.batch_size, base_.reward_model.batch_size);
  EXPECT_FALSE(clrvis.learner.random_first_round());
  // --drlhp-training clrvis: DRLHP trained as CLRVis (the comparison before issue 18)
  options_.drlhp_training = "clrvis";
  ASSERT_TRUE(WriteJobConfig(options_, base_, jobs[4]).ok());
  const RunConfig as_clrvis = *LoadRunConfig(jobs[4].dir + "/config.yaml");
  EXPECT_FALSE(as_clrvis.reward_model.by_epochs());
  EXPECT_FALSE(as_clrvis.learner.random_first_round());
  options_.drlhp_training = "paper";

  options_.mode = ExperimentMode::kLong;
  options_.drlhp_totals = {2000};
  const JobSpec longer = PlanJobs(options_, base_)[1];
  ASSERT_TRUE(WriteJobConfig(options_, base_, longer).ok());
  const RunConfig schedule = *LoadRunConfig(longer.dir + "/config.yaml");
  EXPECT_EQ(schedule.labeler.drlhp.mode, DrlhpMode::kSchedule);
  EXPECT_EQ(schedule.labeler.drlhp.schedule.total, 2000);
  EXPECT_EQ(schedule.labeler.drlhp.schedule.rounds, 3);
}

TEST_F(ExperimentPlanTest, AFinishedJobIsReusedOnlyWithItsConfig) {
  const JobSpec job = PlanJobs(options_, base_)[0];
  ASSERT_TRUE(WriteJobConfig(options_, base_, job).ok());
  std::ofstream(job.dir + "/DONE") << "12\n";
  EXPECT_TRUE(job.finished());
  EXPECT_TRUE(CheckFinishedJob(options_, base_, job).ok());
  options_.clrvis_rounds = 6;  // the command now asks for longer CLRVis runs
  const JobSpec longer = PlanJobs(options_, base_)[0];
  const Status s = CheckFinishedJob(options_, base_, longer);
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.message().find("clrvis-s0"), std::string::npos) << s.ToString();
}

// A job finished by a build that wrote numbers long-hand (0.00029999999999999997 for 0.0003)
// ran the same values: it is collected and resumed; another number is another config
TEST_F(ExperimentPlanTest, AFinishedJobsNumbersAreComparedAsNumbers) {
  const JobSpec job = PlanJobs(options_, base_)[0];
  ASSERT_TRUE(WriteJobConfig(options_, base_, job).ok());
  std::ofstream(job.dir + "/DONE") << "12\n";
  YAML::Node ran = YAML::LoadFile(job.dir + "/config.yaml");
  ASSERT_EQ(ran["labeler"]["simulated_human"]["seconds_per_ranking"].as<std::string>(), "60");
  auto rewrite = [&](const std::string& seconds) {
    ran["labeler"]["simulated_human"]["seconds_per_ranking"] = seconds;
    std::ofstream(job.dir + "/config.yaml") << YAML::Dump(ran) << "\n";
    return CheckFinishedJob(options_, base_, job).code();
  };
  EXPECT_EQ(rewrite("60.000000000000000"), StatusCode::kOk);
  EXPECT_EQ(rewrite("6e1"), StatusCode::kOk);
  EXPECT_EQ(rewrite("60.000001"), StatusCode::kFailedPrecondition);
  EXPECT_EQ(rewrite("60x"), StatusCode::kFailedPrecondition);
  EXPECT_EQ(rewrite(""), StatusCode::kFailedPrecondition);
  ran["env"]["extra"] = 1;  // a key the command's config does not have
  EXPECT_EQ(rewrite("60"), StatusCode::kFailedPrecondition);
}

// The break-even sweep's job of the config's own M is the short-term CLRVis job: the same
// config text (numbers as written, not as yaml-cpp writes a double), so deploy/reproduce.sh
// links the finished one in instead of running it again
TEST_F(ExperimentPlanTest, TheSweepsJobOfTheConfigsMIsTheShortTermJob) {
  std::ofstream(options_.config) << "env: {name: reacher, seed: 10}\n"
                                    "labeler: {simulated_human: {ranked_clusters: 6, "
                                    "seconds_per_ranking: 165.6}}\n";
  base_ = *LoadRunConfig(options_.config);
  options_.seeds = 1;
  const JobSpec short_term = PlanJobs(options_, base_)[0];
  ASSERT_EQ(short_term.name, "clrvis-s0");
  ASSERT_TRUE(WriteJobConfig(options_, base_, short_term).ok());

  ExperimentPlanOptions sweep = options_;
  sweep.out = options_.out + "/sweep";
  sweep.mode = ExperimentMode::kBreakEven;
  sweep.ranked_clusters = {4, 6};
  sweep.drlhp_per_round = {30};
  sweep.ranking_seconds = {{4, 134.6}, {6, 165.6}};
  const std::vector<JobSpec> jobs = PlanJobs(sweep, base_);
  ASSERT_EQ(jobs[1].name, "clrvis-m6-s0");
  ASSERT_TRUE(WriteJobConfig(sweep, base_, jobs[1]).ok());
  std::ifstream written(jobs[1].dir + "/config.yaml");
  const std::string text((std::istreambuf_iterator<char>(written)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("seconds_per_ranking: 165.6}"), std::string::npos) << text;
  // the short-term job's folder as the sweep's (what reproduce.sh's hard link makes)
  std::system(
      ("rm -rf " + jobs[1].dir + " && cp -r " + short_term.dir + " " + jobs[1].dir).c_str());
  std::ofstream(jobs[1].dir + "/DONE") << "12\n";
  EXPECT_TRUE(CheckFinishedJob(sweep, base_, jobs[1]).ok());
  std::system(
      ("rm -rf " + jobs[0].dir + " && cp -r " + short_term.dir + " " + jobs[0].dir).c_str());
  EXPECT_FALSE(CheckFinishedJob(sweep, base_, jobs[0]).ok()) << "M = 4 is another config";
  // a DRLHP job's numbers as written too: 30 comparisons of 5.35 s, its learning rate
  sweep.comparison_seconds = 5.35;
  ASSERT_TRUE(WriteJobConfig(sweep, base_, jobs[2]).ok());
  std::ifstream budget(jobs[2].dir + "/config.yaml");
  const std::string budget_text((std::istreambuf_iterator<char>(budget)),
                                std::istreambuf_iterator<char>());
  EXPECT_NE(budget_text.find("clrvis_seconds_per_round: 160.5}"), std::string::npos) << budget_text;
  EXPECT_NE(budget_text.find("learning_rate: 0.0003\n"), std::string::npos) << budget_text;
}

TEST_F(ExperimentPlanTest, TheCommandRunsOrResumesTheJob) {
  const std::vector<JobSpec> jobs = PlanJobs(options_, base_);
  JobCommand c = CommandOf(options_, base_, jobs[0], "/bin/clrvis");
  EXPECT_TRUE(c.fresh);
  EXPECT_EQ(c.argv[1], "run");
  EXPECT_EQ(c.argv[2], jobs[0].dir + "/config.yaml");
  std::system(("mkdir -p " + jobs[0].run_dir() + " && touch " + jobs[0].run_dir() + "/learner.ckpt")
                  .c_str());
  c = CommandOf(options_, base_, jobs[0], "/bin/clrvis");
  EXPECT_FALSE(c.fresh);
  EXPECT_EQ(c.argv[2], "--resume");
  c = CommandOf(options_, base_, jobs[2], "/bin/clrvis");  // the oracle, from the start
  EXPECT_TRUE(c.fresh);
  EXPECT_EQ(c.argv[1], "oracle");
  EXPECT_NE(std::find(c.argv.begin(), c.argv.end(), "4096"), c.argv.end());  // 4 x 1024 steps
  EXPECT_NE(std::find(c.argv.begin(), c.argv.end(), "10"), c.argv.end());    // its seed
  EXPECT_NE(std::find(c.argv.begin(), c.argv.end(), "--save-every"), c.argv.end());
  EXPECT_EQ(std::find(c.argv.begin(), c.argv.end(), "--resume"), c.argv.end());
  // ... and from its last checkpoint once it has one
  std::system(
      ("mkdir -p " + jobs[2].run_dir() + " && touch " + jobs[2].run_dir() + "/checkpoint.ckpt")
          .c_str());
  c = CommandOf(options_, base_, jobs[2], "/bin/clrvis");
  EXPECT_FALSE(c.fresh);
  ASSERT_GE(c.argv.size(), 2u);
  EXPECT_EQ(c.argv[c.argv.size() - 2], "--resume");
  EXPECT_EQ(c.argv.back(), jobs[2].run_dir() + "/checkpoint.ckpt");
}

TEST(ExperimentMethodTest, NamesParseBackAndOrderAsTheFigures) {
  for (const char* name :
       {"clrvis", "clrvis-m8", "clrvis-nomix", "clrvis-contrastive", "clrvis-reward", "clrvis-n20",
        "drlhp", "drlhp-1000", "drlhp-r30", "oracle"}) {
    auto m = ExperimentMethod::Parse(name);
    ASSERT_TRUE(m.ok()) << name;
    EXPECT_EQ(m->Name(), name);
  }
  for (const char* bad : {"drlhp-", "drlhp-x", "drlhp-0", "ppo", "drlhp-99999999999999", "clrvis-n",
                          "clrvis-n0", "clrvis-n100", "clrvis-nomixed"}) {
    EXPECT_FALSE(ExperimentMethod::Parse(bad).ok()) << bad;
  }
  EXPECT_LT(ExperimentMethod::Clrvis(), ExperimentMethod::Drlhp());
  EXPECT_LT(ExperimentMethod::Clrvis(), ExperimentMethod::NoisyClrvis(10));
  EXPECT_LT(ExperimentMethod::NoisyClrvis(10), ExperimentMethod::NoisyClrvis(20));
  EXPECT_EQ(ExperimentMethod::NoisyClrvis(0), ExperimentMethod::Clrvis());
  EXPECT_LT(ExperimentMethod::ClrvisWithout(ExperimentMethod::Ablation::kRewardOnly),
            ExperimentMethod::Drlhp());
  EXPECT_LT(ExperimentMethod::Drlhp(), ExperimentMethod::Drlhp(1000));
  EXPECT_LT(ExperimentMethod::Drlhp(3000), ExperimentMethod::Drlhp(10000));
  EXPECT_LT(ExperimentMethod::Drlhp(10000), ExperimentMethod::Oracle());
  EXPECT_FALSE(ExperimentMethod::Oracle().takes_feedback());
}

}  // namespace
}  // namespace clrvis::cli
