// Comparing run folders by what they computed: the same files are the same run whatever their
// clocks say; the first difference is named by file and line or byte; a file on one side only
// is a difference. The run record round-trips and a broken one is refused naming it.
#include "deploy/run/run_compare.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "deploy/run/run_record.h"

namespace clrvis::cli {
namespace {

class RunCompareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = ::testing::TempDir() + "/run_compare_" + std::to_string(getpid());
    std::system(
        ("rm -rf " + base_ + " && mkdir -p " + base_ + "/a/maps " + base_ + "/b/maps").c_str());
    for (const char* side : {"a", "b"}) {
      Write(side, "metrics.csv", "round,human_seconds\n0,45.000\n1,90.000\n");
      Write(side, "curve.csv", "update,env_steps\n1,512\n");
      Write(side, "learner.ckpt", std::string("CKPT\0\1\2\3", 8));
      Write(side, "maps/round_000.csv", "state_id,x,y,oracle_reward\n1,0.5,0.25,-1\n");
    }
    Write("a", "metrics_wall.csv", "round,wall_s\n0,12.00\n");  // clocks are not compared
    Write("b", "metrics_wall.csv", "round,wall_s\n0,13.50\n");
    Write("a", "logs.txt", "a");
  }
  void Write(const std::string& side, const std::string& file, const std::string& bytes) {
    std::ofstream(base_ + "/" + side + "/" + file, std::ios::binary) << bytes;
  }
  std::string A() const { return base_ + "/a"; }
  std::string B() const { return base_ + "/b"; }
  std::string base_;
};

TEST_F(RunCompareTest, TheSameComputedFilesAreTheSameRun) {
  std::vector<std::string> compared;
  EXPECT_FALSE(FirstDifference(A(), B(), &compared).has_value());
  EXPECT_EQ(compared, (std::vector<std::string>{"curve.csv", "metrics.csv", "learner.ckpt",
                                                "maps/round_000.csv"}));
}

TEST_F(RunCompareTest, TheFirstDifferenceIsNamedByFileAndLineOrByte) {
  Write("b", "metrics.csv", "round,human_seconds\n0,45.000\n1,91.000\n");
  auto d = FirstDifference(A(), B());
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->file, "metrics.csv");
  EXPECT_EQ(d->where, "line 3");
  EXPECT_EQ(d->a, "1,90.000");
  EXPECT_EQ(d->b, "1,91.000");
  EXPECT_NE(d->Describe().find("metrics.csv, line 3"), std::string::npos);
  Write("b", "metrics.csv", "round,human_seconds\n0,45.000\n1,90.000\n");
  Write("b", "learner.ckpt", std::string("CKPT\0\1\7\3", 8));
  d = FirstDifference(A(), B());
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->file, "learner.ckpt");
  EXPECT_EQ(d->where, "byte 6 (of 8 and 8)");
  EXPECT_EQ(d->a, "0203");
  EXPECT_EQ(d->b, "0703");
}

TEST_F(RunCompareTest, AFileOnOneSideOnlyIsADifference) {
  Write("b", "maps/round_001.csv", "state_id,x,y,oracle_reward\n");
  auto d = FirstDifference(A(), B());
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->file, "maps/round_001.csv");
  EXPECT_EQ(d->where, "only in B");
}

TEST_F(RunCompareTest, TheRunRecordRoundTripsAndABrokenOneIsRefused) {
  RunRecord r;
  r.build = ThisBuild();
  r.seed = 7;
  r.actors = 3;
  r.envs = 2;
  r.local_actors = 1;
  r.resumed_with.push_back(r.build);
  ASSERT_TRUE(WriteRunRecord(A(), r).ok());
  auto back = ReadRunRecord(A());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->build.Flavour(), r.build.Flavour());
  EXPECT_EQ(back->build.binary, r.build.binary);
  EXPECT_EQ(back->seed, 7u);
  EXPECT_EQ(back->actors, 3);
  EXPECT_EQ(back->envs, 2);
  EXPECT_EQ(back->local_actors, 1);
  EXPECT_EQ(back->resumed_with.size(), 1u);
  EXPECT_EQ(ReadRunRecord(B()).status().code(), StatusCode::kNotFound);
  for (const char* text : {"{", "[]", R"({"build": 1, "layout": {}})",
                           R"({"build": {}, "layout": {}, "config": "../x.yaml"})",
                           R"({"build": {}, "layout": {"actors": "two"}})"}) {
    Write("b", "repeat.json", text);
    const auto bad = ReadRunRecord(B());
    ASSERT_FALSE(bad.ok()) << text;
    EXPECT_NE(bad.status().message().find(B() + "/repeat.json"), std::string::npos)
        << bad.status().ToString();
  }
}

// What ThisBuild() says is there, and the flavour is made of it.
TEST(BuildInfoTest, ThisBuildSaysWhatItsBytesDependOn) {
  const BuildInfo b = ThisBuild();
  EXPECT_FALSE(b.compiler.empty());
  EXPECT_FALSE(b.flags.empty());
  EXPECT_FALSE(b.isa.empty());
  EXPECT_FALSE(b.cpu.empty());
  EXPECT_EQ(b.binary.size(), 8u);
  EXPECT_NE(b.Flavour().find(b.flags), std::string::npos);
  EXPECT_NE(b.Flavour().find(b.cpu), std::string::npos);
  EXPECT_EQ(ThisBuild().binary, b.binary);
}

}  // namespace
}  // namespace clrvis::cli
