// NodeTable without DDS: rows by writer (two runs' learners apart), in role order, hostile text
// made displayable, bounded counters and nodes, forgotten when silent, text and JSON.
#include "deploy/run/node_table.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace clrvis::cli {
namespace {

NodeReport Report(const std::string& role, const std::string& id, uint32_t round) {
  NodeReport r;
  r.role = role;
  r.node_id = id;
  r.round = round;
  return r;
}

TEST(NodeTableTest, KeepsOneRowPerWriterInRoleOrder) {
  NodeTable table;
  const auto t0 = NodeTable::Clock::now();
  NodeReport learner = Report("learner", "learner", 2);
  learner.Add("env_steps", 5120);
  learner.Add("total_steps", 15360);
  learner.Add("chunks", 7);  // not a key counter: in the JSON, not the table
  learner.detail = "phase=feedback";
  table.Add("aa", "host-a", Report("actor", "actor-1", 2), t0);
  table.Add("bb", "host-a", Report("actor", "actor-0", 2), t0);
  table.Add("cc", "host-b", learner, t0);
  table.Add("dd", "host-c", Report("learner", "learner", 0), t0);  // another run's
  table.Add("ee", "", Report("embedder", "embedder", 2), t0);
  table.Add("aa", "", Report("actor", "actor-1", 3), t0 + std::chrono::seconds(1));
  const std::vector<NodeTable::Row> rows = table.Rows();
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].report.node_id, "learner");
  EXPECT_EQ(rows[1].report.node_id, "learner");
  EXPECT_EQ(rows[2].report.role, "embedder");
  EXPECT_EQ(rows[3].report.node_id, "actor-0");
  EXPECT_EQ(rows[4].report.node_id, "actor-1");
  EXPECT_EQ(rows[4].report.round, 3u);  // its newer status replaced the older
  EXPECT_EQ(rows[4].host, "host-a");    // and kept the host it announced
  const std::string text = table.Text(t0 + std::chrono::seconds(3));
  EXPECT_NE(text.find("env_steps=5120 total_steps=15360 · phase=feedback"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("chunks=7"), std::string::npos) << text;
  EXPECT_NE(text.find("  3.0s  "), std::string::npos) << text;  // the learner's age
  const nlohmann::json json = nlohmann::json::parse(table.Json(t0 + std::chrono::seconds(3)));
  ASSERT_EQ(json.size(), 5u);
  EXPECT_EQ(json[0]["host"], "host-b");
  EXPECT_EQ(json[0]["counters"]["chunks"], 7);
  EXPECT_EQ(json[0]["health"], "ok");
  EXPECT_DOUBLE_EQ(json[4]["age_s"].get<double>(), 2.0);
  EXPECT_EQ(text.find("CERTIFICATE"), std::string::npos) << text;  // none without security
  table.Forget(t0 + NodeTable::kForgetAfter + std::chrono::milliseconds(500));
  EXPECT_EQ(table.size(), 1u);  // actor-1 was heard a second later
}

TEST(NodeTableTest, UnderDdsSecurityEachNodesCertificateIsShown) {
  NodeTable table;
  const auto t0 = NodeTable::Clock::now();
  table.Add("aa", "host-3", Report("actor", "actor-0", 1), t0, "actor-host3");
  table.Add("bb", "host-1", Report("learner", "learner", 1), t0, "learner");
  const std::string text = table.Text(t0);
  EXPECT_NE(text.find("CERTIFICATE"), std::string::npos) << text;
  EXPECT_NE(text.find("host-3  actor-host3  ok"), std::string::npos) << text;
  const nlohmann::json json = nlohmann::json::parse(table.Json(t0));
  EXPECT_EQ(json[0]["identity"], "learner");
  EXPECT_EQ(json[1]["identity"], "actor-host3");
}

TEST(NodeTableTest, AHostileStatusCannotMoveTheCursorNorGrowTheTable) {
  NodeTable table;
  const auto t0 = NodeTable::Clock::now();
  NodeReport r = Report("actor\x1b[2J", std::string(1000, 'x') + "\n", 1);
  r.detail = "\x1b]0;owned\x07 and \r more" + std::string(10000, 'y');
  for (int i = 0; i < 1000; ++i) r.Add("c" + std::to_string(i), 1);
  table.Add("aa", "evil\x1b[H", r, t0);
  const NodeTable::Row row = table.Rows()[0];
  EXPECT_EQ(row.report.role, "actor?[2J");
  EXPECT_EQ(row.report.node_id.size(), 48u);
  EXPECT_LE(row.report.detail.size(), NodeTable::kMaxText);
  EXPECT_EQ(row.report.counters.size(), NodeTable::kMaxCounters);
  EXPECT_EQ(row.host, "evil?[H");
  std::string text = table.Text(t0);
  for (size_t at; (at = text.find("·")) != std::string::npos;)
    text.erase(at, 2);  // the table's own
  for (char c : text) EXPECT_TRUE(c == '\n' || (c >= 0x20 && c < 0x7f)) << static_cast<int>(c);
  for (size_t i = 0; i < 2 * NodeTable::kMaxNodes; ++i) {
    table.Add("w" + std::to_string(i), "h", Report("actor", "a", 0),
              t0 + std::chrono::milliseconds(i));
  }
  EXPECT_EQ(table.size(), NodeTable::kMaxNodes);
  EXPECT_EQ(table.Rows().back().report.node_id, "a");
}

}  // namespace
}  // namespace clrvis::cli
