// NodeReport: its JSON form round-trips (the status files nodes leave), and a file that is not
// a report is refused naming what is wrong.
#include "core/node_report.h"

#include <gtest/gtest.h>

#include <fstream>

namespace clrvis {
namespace {

TEST(NodeReportTest, StatusFileRoundTrips) {
  NodeReport r;
  r.role = "learner";
  r.node_id = "learner";
  r.round = 3;
  r.health = Health::kStopping;
  r.detail = "phase=done";
  r.Add("chunks", 120);
  r.Add("malformed_chunks", 0);
  r.Add("human_ms", uint64_t{1} << 50);
  const std::string path = ::testing::TempDir() + "/node_report.json";
  ASSERT_TRUE(WriteReport(r, path).ok());
  auto back = ReadReport(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->role, "learner");
  EXPECT_EQ(back->round, 3u);
  EXPECT_EQ(back->health, Health::kStopping);
  EXPECT_EQ(back->detail, "phase=done");
  EXPECT_EQ(back->counters, r.counters);  // in order
  EXPECT_EQ(back->Counter("human_ms"), std::optional<uint64_t>(uint64_t{1} << 50));
  EXPECT_FALSE(back->Counter("frames").has_value());
}

TEST(NodeReportTest, MalformedFilesAreRefused) {
  EXPECT_FALSE(NodeReport::FromJson("not json", "x").ok());
  EXPECT_FALSE(NodeReport::FromJson(R"({"role":"actor"})", "x").ok());
  const Status s =
      NodeReport::FromJson(
          R"({"role":"a","node_id":"a","round":0,"detail":"","health":"fine","counters":{}})",
          "f.json")
          .status();
  EXPECT_NE(s.message().find("health"), std::string::npos) << s.ToString();
  EXPECT_EQ(ReadReport(::testing::TempDir() + "/no_such_report.json").status().code(),
            StatusCode::kNotFound);
}

}  // namespace
}  // namespace clrvis
