// The clrvis binary's tool subcommands as a user runs them: outputs appear where asked (nested
// directories included), bad input exits 2 with a message naming what is wrong.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>

#include "core/build_info.h"
#include "core/mcap/mcap.h"
#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;

bool Exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

// runs `clrvis ARGS > out 2> err` and returns the exit code
int Clrvis(const std::string& args, const std::string& out, const std::string& err) {
  auto p = testing::StartProcess(
      {"/bin/sh", "-c",
       testing::BuiltProgram("deploy/clrvis") + " " + args + " > " + out + " 2> " + err});
  EXPECT_TRUE(p.has_value());
  auto code = p->Wait(120s);
  EXPECT_TRUE(code.has_value());
  return code.value_or(-1);
}

class CliTest : public ::testing::Test {
 protected:
  std::string dir_ = ::testing::TempDir() + "/cli_" + std::to_string(getpid());
  std::string out_ = dir_ + ".out", err_ = dir_ + ".err";
};

TEST_F(CliTest, OracleWritesItsRunIntoNestedDirectories) {
  ASSERT_EQ(Clrvis("oracle --env reacher --steps 1024 --out " + dir_ +
                       "/runs/a --frames 3 "
                       "--eval-episodes 1",
                   out_, err_),
            0)
      << ReadFile(err_);
  for (const char* f : {"curve.csv", "episodes.csv", "eval.csv", "final.ckpt"}) {
    EXPECT_TRUE(Exists(dir_ + "/runs/a/" + f)) << f;
  }
  EXPECT_TRUE(Exists(dir_ + "/runs/a/frames/step_0001.png"));
  // the learner's curve schema, one row per update (1024 steps of 512); one evaluation episode
  const std::string curve = ReadFile(dir_ + "/runs/a/curve.csv");
  EXPECT_EQ(curve.rfind("update,env_steps,round,episodes,oracle_return,learned_return,", 0), 0u)
      << curve;
  EXPECT_EQ(std::count(curve.begin(), curve.end(), '\n'), 3) << curve;
  const std::string eval = ReadFile(dir_ + "/runs/a/eval.csv");
  EXPECT_EQ(eval.rfind("episode,oracle_return\n0,-", 0), 0u) << eval;  // a Reacher return < 0
}

// `clrvis --version` says what a run's bytes depend on besides its config (the flavour of the
// build: the one core/build_info.h reports to this test, built with the same flags); `clrvis`
// alone is a usage error that shows the subcommands, an unknown one names the nearest; a node's
// refused option exits 2.
TEST_F(CliTest, VersionSaysTheBuildAndAMissingSubcommandIsAUsageError) {
  ASSERT_EQ(Clrvis("--version", out_, err_), 0) << ReadFile(err_);
  const std::string version = ReadFile(out_);
  EXPECT_EQ(version.rfind("clrvis ", 0), 0u) << version;
  EXPECT_NE(version.find("(commit "), std::string::npos) << version;
  EXPECT_NE(version.find("\n" + ThisBuild().Flavour() + "\n"), std::string::npos) << version;
  EXPECT_EQ(Clrvis("", out_, err_), 2);
  EXPECT_NE((ReadFile(out_) + ReadFile(err_)).find("run"), std::string::npos);
  // an unknown subcommand is an error with the nearest names, also with --help after it, and
  // at every level of subcommands
  for (const char* args : {"rnu", "rnu --help"}) {
    EXPECT_EQ(Clrvis(args, out_, err_), 2) << args;
    EXPECT_NE(ReadFile(err_).find("clrvis: 'rnu' is not a command; the nearest: run"),
              std::string::npos)
        << ReadFile(err_);
  }
  EXPECT_EQ(Clrvis("security exprot --help", out_, err_), 2);
  EXPECT_NE(ReadFile(err_).find("clrvis security: 'exprot' is not a command; the nearest: export"),
            std::string::npos)
      << ReadFile(err_);
  EXPECT_EQ(Clrvis("run --help", out_, err_), 0);  // a command's own help still works
  EXPECT_NE(ReadFile(out_).find("--resume"), std::string::npos);
  // an actor computes nothing of its own seed: it has none to take
  EXPECT_EQ(Clrvis("actor --config x.yaml --seed 3", out_, err_), 2);
}

// Resumed from a checkpoint into its own folder (whose files went on past it, as a killed run's
// do), `clrvis oracle` writes the same bytes as the run that never stopped.
TEST_F(CliTest, OracleResumedFromItsCheckpointWritesTheSameBytes) {
  // 20 updates of 512 steps; the last checkpoint after update 14
  const std::string args =
      "oracle --env reacher --steps 10240 --frames 0 --eval-episodes 2 --save-every 7 --out ";
  ASSERT_EQ(Clrvis(args + dir_ + "/straight", out_, err_), 0) << ReadFile(err_);
  ASSERT_EQ(Clrvis(args + dir_ + "/resumed", out_, err_), 0) << ReadFile(err_);
  ASSERT_EQ(
      Clrvis(args + dir_ + "/resumed --resume " + dir_ + "/resumed/checkpoint.ckpt", out_, err_), 0)
      << ReadFile(err_);
  EXPECT_NE(ReadFile(out_).find("resumed from"), std::string::npos) << ReadFile(out_);
  for (const char* f : {"curve.csv", "episodes.csv", "eval.csv", "final.ckpt"}) {
    const std::string straight = ReadFile(dir_ + "/straight/" + f);
    EXPECT_FALSE(straight.empty()) << f;
    EXPECT_EQ(ReadFile(dir_ + "/resumed/" + f), straight) << f;
  }
}

TEST_F(CliTest, RenderAndTsneTools) {
  ASSERT_EQ(Clrvis("render --env swimmer --steps 40 --every 10 --out " + dir_ + "/r/s", out_, err_),
            0)
      << ReadFile(err_);
  EXPECT_TRUE(Exists(dir_ + "/r/s/frame_000003.png"));
  EXPECT_TRUE(Exists(dir_ + "/r/s/states.csv"));
  // t-SNE of a CSV: 60 points in 3-D
  const std::string csv = dir_ + "_points.csv";
  {
    std::ofstream p(csv);
    p << "a,b,c\n";
    for (int i = 0; i < 60; ++i) p << i % 3 * 10 + 0.1 * i << "," << (i % 7) << "," << -i << "\n";
  }
  ASSERT_EQ(Clrvis("tsne " + csv + " " + dir_ + "_map.csv --perplexity 10 --quiet", out_, err_), 0)
      << ReadFile(err_);
  const std::string map = ReadFile(dir_ + "_map.csv");
  EXPECT_EQ(std::count(map.begin(), map.end(), '\n'), 60);
  // perplexity too large for 60 points
  EXPECT_EQ(Clrvis("tsne " + csv + " " + dir_ + "_x.csv --perplexity 80", out_, err_), 2);
  EXPECT_NE(ReadFile(err_).find("perplexity"), std::string::npos);
  // the end behaviour of a folder that holds no run: a clear error, no file
  EXPECT_EQ(Clrvis("behaviour " + dir_ + "_none --out " + dir_ + "_b.png", out_, err_), 1);
  EXPECT_NE(ReadFile(err_).find(dir_ + "_none/config.yaml"), std::string::npos) << ReadFile(err_);
  EXPECT_FALSE(Exists(dir_ + "_b.png"));
}

TEST_F(CliTest, BadConfigNamesFileFieldAndExpectation) {
  const std::string config = dir_ + "_bad.yaml";
  std::ofstream(config) << "env:\n  name: reacher\nppo:\n  n_steps: many\n";
  EXPECT_EQ(Clrvis("config check " + config, out_, err_), 2);
  const std::string err = ReadFile(err_);
  EXPECT_NE(err.find(config + ":4"), std::string::npos) << err;
  EXPECT_NE(err.find("ppo.n_steps"), std::string::npos) << err;
  EXPECT_EQ(
      Clrvis("config check " + std::string(CLRVIS_SOURCE_DIR) + "/deploy/configs/half_cheetah.yaml",
             out_, err_),
      0);
  EXPECT_EQ(Clrvis("oracle --env hopper --out " + dir_ + "/h", out_, err_), 2);
  EXPECT_NE(ReadFile(err_).find("hopper"), std::string::npos);
  EXPECT_EQ(Clrvis("--help", out_, err_), 0);
  EXPECT_NE(ReadFile(out_).find("oracle"), std::string::npos);
}

// The CAs' keys stay in their own (offline) folder: `clrvis run` refuses a keystore that holds
// one, naming the file, before it starts anything; the same keystore without it is taken.
TEST_F(CliTest, ARunRefusesAKeystoreThatHoldsACaKey) {
  const std::string keys = dir_ + "_keys";
  std::system(("rm -rf " + keys + " " + keys + ".ca " + dir_ + "_run*").c_str());
  ASSERT_EQ(Clrvis("security init " + keys, out_, err_), 0) << ReadFile(err_);
  EXPECT_NE(ReadFile(out_).find(keys + ".ca"), std::string::npos) << ReadFile(out_);
  EXPECT_FALSE(Exists(keys + "/identity_ca.key.pem"));
  ASSERT_EQ(std::system(("cp " + keys + ".ca/permissions_ca.key.pem " + keys + "/").c_str()), 0);
  const std::string config = dir_ + "_secure.yaml";
  std::ofstream(config) << "env:\n  name: reacher\nsecurity: {keystore: " << keys << "}\n";
  EXPECT_EQ(Clrvis("run " + config + " --out " + dir_ + "_run", out_, err_), 2);
  const std::string err = ReadFile(err_);
  EXPECT_NE(err.find(keys + "/permissions_ca.key.pem"), std::string::npos) << err;
  EXPECT_NE(err.find("offline"), std::string::npos) << err;
  EXPECT_FALSE(Exists(dir_ + "_run"));  // nothing was made
  // nor does a node take it
  EXPECT_EQ(Clrvis("actor --config " + config, out_, err_), 2);
  EXPECT_NE(ReadFile(err_).find("permissions_ca.key.pem"), std::string::npos) << ReadFile(err_);
  std::system(("rm -rf " + keys + " " + keys + ".ca " + config).c_str());
}

// The fault switch is for tests: without CLRVIS_TEST_FAULTS=1 an actor refuses it (exit 2,
// saying how), so no real run has a stuck actor by mistake; an unknown fault is refused too.
TEST_F(CliTest, TheFaultSwitchIsRefusedOutsideATest) {
  const std::string config = dir_ + "_fault.yaml";
  std::ofstream(config) << "env:\n  name: reacher\n";
  unsetenv("CLRVIS_TEST_FAULTS");
  EXPECT_EQ(Clrvis("actor --config " + config + " --fault never-deliver", out_, err_), 2);
  EXPECT_NE(ReadFile(err_).find("CLRVIS_TEST_FAULTS=1"), std::string::npos) << ReadFile(err_);
  EXPECT_EQ(Clrvis("actor --config " + config + " --fault slow", out_, err_), 2);
  EXPECT_NE(ReadFile(err_).find("never-deliver"), std::string::npos) << ReadFile(err_);
}

TEST_F(CliTest, CalibratePrintsTheAverageSecondsPerEnvironment) {
  const std::string log = dir_ + ".jsonl";
  std::ofstream(log) << R"({"round":0,"env":"reacher","human_seconds":41})"
                        "\n"
                     << R"({"round":1,"env":"reacher","human_seconds":37})"
                        "\n";
  ASSERT_EQ(Clrvis("calibrate " + log, out_, err_), 0) << ReadFile(err_);
  EXPECT_NE(ReadFile(out_).find("seconds_per_ranking: 39.0"), std::string::npos) << ReadFile(out_);
  std::ofstream(log, std::ios::app) << R"({"round":2,"env":"reacher"})"
                                       "\n";
  EXPECT_EQ(Clrvis("calibrate " + log, out_, err_), 2);
  EXPECT_NE(ReadFile(err_).find(".jsonl:3"), std::string::npos) << ReadFile(err_);
  EXPECT_EQ(Clrvis("calibrate", out_, err_), 2) << "no logs at all";
  EXPECT_NE(ReadFile(err_).find("--comparisons"), std::string::npos) << ReadFile(err_);
}

// A person's comparisons (the comparison page's log) calibrate DRLHP's seconds a comparison,
// beside the rankings' seconds when both are given.
TEST_F(CliTest, CalibrateChargesAComparisonWhatAPersonSpentOnIt) {
  const std::string rankings = dir_ + "_rankings.jsonl";
  std::ofstream(rankings) << R"({"round":0,"env":"reacher","human_seconds":160})"
                             "\n";
  const std::string comparisons = dir_ + "_comparisons.jsonl";
  std::ofstream(comparisons)
      << R"({"round":1,"env":"reacher","labeler_id":"human-0","index":0,"first":1,"second":2,)"
         R"("choice":"left","seconds":5,"states":[[1,[0.5]],[2,[0.25]]]})"
         "\n"
      << R"({"round":1,"env":"reacher","labeler_id":"human-0","index":1,"first":3,"second":4,)"
         R"("choice":"skip","seconds":2,"states":[[3,[0.5]],[4,[0.25]]]})"
         "\n"
      << R"({"round":1,"env":"reacher","labeler_id":"human-0","index":2,"first":5,"second":6,)"
         R"("choice":"equal","seconds":4,"states":[[5,[0.5]],[6,[0.25]]]})"
         "\n";
  ASSERT_EQ(Clrvis("calibrate " + rankings + " --comparisons " + comparisons, out_, err_), 0)
      << ReadFile(err_);
  const std::string out = ReadFile(out_);
  EXPECT_NE(out.find("reacher: labeler: {simulated_human: {seconds_per_ranking: 160.0}, drlhp: "
                     "{clrvis_seconds_per_round: 160.0, seconds_per_comparison: 5.50}}"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("--comparison-seconds 5.50"), std::string::npos) << out;
  ASSERT_EQ(Clrvis("calibrate --comparisons " + comparisons, out_, err_), 0) << ReadFile(err_);
  EXPECT_NE(ReadFile(out_).find("reacher: labeler: {drlhp: {seconds_per_comparison: 5.50}}"),
            std::string::npos)
      << ReadFile(out_);
  // a ranking log given as comparisons is refused, naming its line
  EXPECT_EQ(Clrvis("calibrate --comparisons " + rankings, out_, err_), 2);
  EXPECT_NE(ReadFile(err_).find("_rankings.jsonl:1"), std::string::npos) << ReadFile(err_);
}

TEST_F(CliTest, CaptureInfoDescribesACaptureAndSaysWhenItWasCutShort) {
  const std::string file = dir_ + ".mcap";
  {
    mcap::WriterOptions o;
    o.chunk_size = 4096;
    auto w = std::move(mcap::McapWriter::Open(file, o)).value();
    const uint16_t s = *w->AddSchema("clrvis::msg::StateMap", "omgidl", "struct StateMap {};");
    const uint16_t c = *w->AddChannel("clrvis/StateMap", s, "cdr", {{"qos", "events"}});
    for (uint32_t k = 0; k < 50; ++k) {
      ASSERT_TRUE(
          w->Write({c, k, k * 1000000000ull, k * 1000000000ull, std::string(500, 'x')}).ok());
    }
    ASSERT_TRUE(w->Close().ok());
  }
  ASSERT_EQ(Clrvis("capture info " + file, out_, err_), 0) << ReadFile(err_);
  const std::string out = ReadFile(out_);
  EXPECT_NE(out.find("50 messages"), std::string::npos) << out;
  EXPECT_NE(out.find("over 49.000 s"), std::string::npos) << out;
  EXPECT_NE(out.find("clrvis/StateMap"), std::string::npos) << out;
  EXPECT_NE(out.find("events"), std::string::npos) << out;
  EXPECT_EQ(out.find("cut short"), std::string::npos) << out;
  EXPECT_NE(out.find("(from its summary)"), std::string::npos) << out;
  ASSERT_EQ(Clrvis("capture info --verify " + file, out_, err_), 0) << ReadFile(err_);
  EXPECT_NE(ReadFile(out_).find("verified: 50 messages read"), std::string::npos) << ReadFile(out_);
  const std::string whole = ReadFile(file);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << whole.substr(0, whole.size() / 2);
  ASSERT_EQ(Clrvis("capture info " + file, out_, err_), 0) << ReadFile(err_);
  EXPECT_NE(ReadFile(out_).find("cut short"), std::string::npos) << ReadFile(out_);
  std::ofstream(file, std::ios::trunc) << "not a capture";
  EXPECT_EQ(Clrvis("capture info " + file, out_, err_), 2);
  EXPECT_NE(ReadFile(err_).find("not an MCAP file"), std::string::npos) << ReadFile(err_);
}

}  // namespace
}  // namespace clrvis
