#include "deploy/run/run_config.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <tuple>

namespace clrvis {
namespace {

// writes `text` to a fresh file in the test's temp dir and returns its path
std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigTest, DefaultsAreThePapersAndValidate) {
  RunConfig config;
  config.file = "defaults";
  EXPECT_TRUE(config.Validate().ok());
  EXPECT_EQ(config.render.width, 100);
  EXPECT_EQ(config.render.height, 100);
}

TEST(ConfigTest, LoadsTheShippedConfigs) {
  for (const char* env : {"reacher", "swimmer", "half_cheetah"}) {
    const std::string path = std::string(CLRVIS_SOURCE_DIR) + "/deploy/configs/" + env + ".yaml";
    auto config = LoadRunConfig(path);
    ASSERT_TRUE(config.ok()) << config.status().ToString();
    EXPECT_EQ(config->env.name, env);
  }
}

TEST(ConfigTest, ReadsFieldsAndKeepsDefaultsForAbsentOnes) {
  auto config = LoadRunConfig(WriteFile("ok.yaml", "env:\n  name: swimmer\n  seed: 7\n"));
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->env.name, "swimmer");
  EXPECT_EQ(config->env.seed, 7u);
  EXPECT_EQ(config->render.width, 100);
}

// the simulated human's noise (none by default), and a share out of range named with its file
TEST(ConfigTest, ReadsTheSimulatedHumansNoise) {
  EXPECT_TRUE(RunConfig().labeler.simulated_human.noise.none());
  auto config = LoadRunConfig(
      WriteFile("noise.yaml", "labeler:\n  simulated_human:\n    noise: {mix: 0.1, swap: 0.2}\n"));
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_DOUBLE_EQ(config->labeler.simulated_human.noise.mix, 0.1);
  EXPECT_DOUBLE_EQ(config->labeler.simulated_human.noise.swap, 0.2);
  const std::string path =
      WriteFile("noise_bad.yaml", "labeler:\n  simulated_human:\n    noise: {swap: 1.5}\n");
  auto bad = LoadRunConfig(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("simulated_human.noise.swap"), std::string::npos)
      << bad.status().ToString();
  EXPECT_NE(bad.status().message().find(path), std::string::npos) << bad.status().ToString();
}

// a misspelt key must not silently fall back to the default
TEST(ConfigTest, UnknownFieldNamesFileLineAndField) {
  const std::string path = WriteFile("typo.yaml", "env:\n  name: reacher\n  sed: 3\n");
  auto config = LoadRunConfig(path);
  ASSERT_FALSE(config.ok());
  const std::string& m = config.status().message();
  EXPECT_NE(m.find(path + ":3"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown field 'env.sed'"), std::string::npos) << m;
  EXPECT_NE(m.find("seed"), std::string::npos) << m;  // lists the known fields
}

// a section or field given twice must not silently keep the first
TEST(ConfigTest, RepeatedFieldNamesFileLineAndField) {
  const std::string path = WriteFile(
      "twice.yaml", "learner:\n  rounds: 8\nenv:\n  name: reacher\nlearner:\n  rounds: 2\n");
  auto config = LoadRunConfig(path);
  ASSERT_FALSE(config.ok());
  const std::string& m = config.status().message();
  EXPECT_NE(m.find(path + ":5"), std::string::npos) << m;
  EXPECT_NE(m.find("'learner' is given twice"), std::string::npos) << m;
  auto nested = LoadRunConfig(WriteFile("twice2.yaml", "env:\n  name: reacher\n  name: swimmer\n"));
  ASSERT_FALSE(nested.ok());
  EXPECT_NE(nested.status().message().find("'env.name' is given twice"), std::string::npos);
}

TEST(ConfigTest, WrongTypeNamesFieldAndExpectation) {
  const std::string path = WriteFile("type.yaml", "render:\n  width: wide\n");
  auto config = LoadRunConfig(path);
  ASSERT_FALSE(config.ok());
  const std::string& m = config.status().message();
  EXPECT_NE(m.find(path + ":2"), std::string::npos) << m;
  EXPECT_NE(m.find("field 'render.width'"), std::string::npos) << m;
  EXPECT_NE(m.find("expected an integer, got 'wide'"), std::string::npos) << m;
}

// a choice (labeler.kind, labeler.drlhp.mode) is one of its names; the error lists them
TEST(ConfigTest, ChoicesAreReadByNameAndOthersListTheNames) {
  auto config = LoadRunConfig(
      WriteFile("choice.yaml", "labeler:\n  kind: drlhp\n  drlhp: {mode: schedule}\n"));
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->labeler.kind, LabelerKind::kDrlhp);
  EXPECT_EQ(config->labeler.drlhp.mode, DrlhpMode::kSchedule);
  EXPECT_EQ(RunConfig().labeler.kind, LabelerKind::kSimulated);  // the default
  const std::string path = WriteFile("badchoice.yaml", "labeler:\n  kind: robot\n");
  const Status s = LoadRunConfig(path).status();
  EXPECT_NE(s.message().find(path + ":2"), std::string::npos) << s.ToString();
  EXPECT_NE(s.message().find("field 'labeler.kind': expected one of simulated, drlhp, human, "
                             "got 'robot'"),
            std::string::npos)
      << s.ToString();
  EXPECT_FALSE(LoadRunConfig(WriteFile("listchoice.yaml", "labeler:\n  kind: [a]\n")).ok());
}

TEST(ConfigTest, TheMapsBlocksAreReadByName) {
  for (const auto& [name, contrastive, reward] : std::vector<std::tuple<std::string, bool, bool>>{
           {"both", true, true}, {"contrastive", true, false}, {"reward", false, true}}) {
    auto config =
        LoadRunConfig(WriteFile("blocks_" + name + ".yaml", "embedder: {blocks: " + name + "}\n"));
    ASSERT_TRUE(config.ok()) << config.status().ToString();
    EXPECT_EQ(config->embedder.map.use_contrastive, contrastive) << name;
    EXPECT_EQ(config->embedder.map.use_reward, reward) << name;
  }
  EXPECT_TRUE(RunConfig().embedder.map.use_contrastive && RunConfig().embedder.map.use_reward);
  const Status s =
      LoadRunConfig(WriteFile("blocks_bad.yaml", "embedder: {blocks: none}\n")).status();
  EXPECT_NE(s.message().find("expected one of both, contrastive, reward"), std::string::npos)
      << s.ToString();
}

TEST(ConfigTest, DrlhpByDisagreementNeedsAnEnsemble) {
  const std::string drlhp =
      "labeler: {kind: drlhp, drlhp: {query_selection: disagreement, candidates: 20}}\n";
  const Status single = LoadRunConfig(WriteFile("one.yaml", drlhp)).status();
  EXPECT_NE(single.message().find("field 'reward_model.ensemble'"), std::string::npos)
      << single.ToString();
  auto config = LoadRunConfig(WriteFile("three.yaml", drlhp + "reward_model: {ensemble: 3}\n"));
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->labeler.drlhp.query_selection, QuerySelection::kDisagreement);
  EXPECT_EQ(config->labeler.drlhp.candidates, 20);
  EXPECT_EQ(config->reward_model.ensemble, 3);
  EXPECT_EQ(RunConfig().labeler.drlhp.query_selection, QuerySelection::kUniform);  // the paper's
  EXPECT_EQ(RunConfig().reward_model.ensemble, 1);
  EXPECT_FALSE(LoadRunConfig(WriteFile("many.yaml", "reward_model: {ensemble: 17}\n")).ok());
  EXPECT_FALSE(LoadRunConfig(WriteFile("none.yaml", "labeler: {drlhp: {candidates: 0}}\n")).ok());
}

// a field an older config may still use says what it is called now
TEST(ConfigTest, ARenamedFieldSaysItsNewName) {
  const Status s =
      LoadRunConfig(WriteFile("renamed.yaml", "reward_model:\n  steps_per_iteration: 100\n"))
          .status();
  EXPECT_NE(s.message().find("unknown field 'reward_model.steps_per_iteration'"), std::string::npos)
      << s.ToString();
  EXPECT_NE(s.message().find("it is called 'steps_per_round' now"), std::string::npos)
      << s.ToString();
  // the rollout's timeout became every unit of work's progress deadline (issue 33)
  const Status t =
      LoadRunConfig(WriteFile("timeout.yaml", "learner:\n  rollout_timeout_s: 5\n")).status();
  EXPECT_NE(t.message().find("it is called 'progress_deadline_s' now"), std::string::npos)
      << t.ToString();
}

TEST(ConfigTest, NegativeSeedIsRejected) {
  auto config = LoadRunConfig(WriteFile("neg.yaml", "env:\n  seed: -1\n"));
  ASSERT_FALSE(config.ok());
  EXPECT_NE(config.status().message().find("env.seed"), std::string::npos);
}

TEST(ConfigTest, OutOfRangeValueFailsValidate) {
  auto config = LoadRunConfig(WriteFile("range.yaml", "env:\n  name: hopper\n"));
  ASSERT_FALSE(config.ok());
  const std::string& m = config.status().message();
  EXPECT_NE(m.find("field 'env.name'"), std::string::npos) << m;
  EXPECT_NE(m.find("got 'hopper'"), std::string::npos) << m;
}

TEST(ConfigTest, ThreadCountsAreReadAndANegativeOneIsRejected) {
  auto config =
      LoadRunConfig(WriteFile("threads.yaml", "embedder:\n  threads: 3\nlearner:\n  threads: 1\n"));
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->embedder.threads, 3);
  EXPECT_EQ(config->learner.threads, 1);
  for (const char* section : {"embedder", "learner"}) {
    auto bad =
        LoadRunConfig(WriteFile("threads_bad.yaml", std::string(section) + ":\n  threads: -1\n"));
    ASSERT_FALSE(bad.ok()) << section;
    const std::string& m = bad.status().message();
    EXPECT_NE(m.find("field '" + std::string(section) + ".threads'"), std::string::npos) << m;
  }
}

TEST(ConfigTest, DrlhpsTrainingFieldsAreReadAndCheckedByName) {
  auto config = LoadRunConfig(
      WriteFile("table1.yaml",
                "learner:\n  first_round_states: random\nreward_model:\n  schedule: epochs\n"
                "  initial_epochs: 150\n  epochs_per_round: 3\n"));
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_TRUE(config->learner.random_first_round());
  EXPECT_TRUE(config->reward_model.by_epochs());
  EXPECT_EQ(config->reward_model.initial_epochs, 150);
  EXPECT_EQ(config->reward_model.epochs_per_round, 3);
  const std::pair<const char*, const char*> bad[] = {
      {"learner:\n  first_round_states: sometimes\n", "learner.first_round_states"},
      {"reward_model:\n  schedule: forever\n", "reward_model.schedule"},
      {"reward_model:\n  epochs_per_round: -2\n", "reward_model.epochs_per_round"}};
  for (const auto& [text, field] : bad) {
    auto refused = LoadRunConfig(WriteFile("table1_bad.yaml", text));
    ASSERT_FALSE(refused.ok()) << text;
    EXPECT_NE(refused.status().message().find(field), std::string::npos)
        << refused.status().message();
  }
}

TEST(ConfigTest, DrlhpScheduleWithARoundWithoutComparisonsIsRejected) {
  // 8 rounds after the first and 3 comparisons: rounds would get none and the learner wait
  auto few = LoadRunConfig(WriteFile(
      "few.yaml",
      "labeler:\n  kind: drlhp\n  drlhp:\n    mode: schedule\n    schedule: {total: 3}\n"));
  ASSERT_FALSE(few.ok());
  EXPECT_NE(few.status().message().find("field 'labeler.drlhp.schedule.total'"), std::string::npos)
      << few.status().message();
  // a schedule shorter than the learner's rounds
  auto short_schedule = LoadRunConfig(
      WriteFile("short.yaml",
                "learner:\n  rounds: 8\nlabeler:\n  kind: drlhp\n  drlhp:\n    mode: schedule\n"
                "    schedule: {total: 1000, rounds: 3}\n"));
  ASSERT_FALSE(short_schedule.ok());
  const std::string& m = short_schedule.status().message();
  EXPECT_NE(m.find("field 'labeler.drlhp.schedule.rounds'"), std::string::npos) << m;
  EXPECT_NE(m.find("learner.rounds - 1 = 7, got 3"), std::string::npos) << m;
  // the experiment's long mode: rounds - 1 rounds after the first
  EXPECT_TRUE(LoadRunConfig(WriteFile("long.yaml",
                                      "learner:\n  rounds: 8\nlabeler:\n  kind: drlhp\n"
                                      "  drlhp:\n    mode: schedule\n"
                                      "    schedule: {total: 1000, rounds: 7}\n"))
                  .ok());
}

TEST(ConfigTest, SectionThatIsNotAMappingIsRejected) {
  auto config = LoadRunConfig(WriteFile("scalar.yaml", "env: reacher\n"));
  ASSERT_FALSE(config.ok());
  EXPECT_NE(config.status().message().find("field 'env': expected a mapping"), std::string::npos)
      << config.status().message();
}

TEST(ConfigTest, MissingFileAndSyntaxErrorAreClear) {
  auto missing = LoadRunConfig("/nonexistent/run.yaml");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("/nonexistent/run.yaml"), std::string::npos);

  const std::string path = WriteFile("syntax.yaml", "env:\n  name: [reacher\n");
  auto broken = LoadRunConfig(path);
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.status().message().find(path), std::string::npos);
  EXPECT_NE(broken.status().message().find("YAML syntax error"), std::string::npos);
}

}  // namespace
}  // namespace clrvis
