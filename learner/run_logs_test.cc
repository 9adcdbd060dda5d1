// The run's CSV logs: one header, a row per call, the clock in its own file, a resumed run
// that drops the rows written after its checkpoint instead of writing them twice, and a row
// torn by a crash dropped.
#include "learner/run_logs.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

namespace clrvis {
namespace {

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// an empty folder
std::string Fresh(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name + std::to_string(getpid());
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  return dir;
}

UpdateLog Update(int64_t update) {
  UpdateLog log;
  log.update = update;
  log.global_step = update * 512;
  log.stats.learning_rate = 3e-4;
  log.stats.approx_kl = 0.01;
  log.collect_seconds = 0.25;
  log.update_seconds = 0.125;
  log.episodes = {{0, -10.0, 1.0, 50}, {0, -20.0, 2.0, 50}};
  return log;
}

TEST(RunLogsTest, CurveRowsInTheOneSchemaTheirClockBeside) {
  const std::string dir = Fresh("curve");
  auto curve = std::move(CurveLog::Open(dir)).value();
  ASSERT_TRUE(curve->Append(Update(1), 2, 12.5).ok());
  UpdateLog empty = Update(2);
  empty.episodes.clear();
  ASSERT_TRUE(curve->Append(empty, 2, 13).ok());
  const auto lines = Lines(dir + "/curve.csv");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "update,env_steps,round,episodes,oracle_return,learned_return,learning_rate,pg_loss,"
            "v_loss,entropy,approx_kl,clip_fraction,explained_variance,grad_norm");
  EXPECT_EQ(lines[1], "1,512,2,2,-15,1.5,0.0003,0,0,0,0.01,0,0,0");
  EXPECT_EQ(lines[2].rfind("2,1024,2,0,nan,nan,", 0), 0u) << lines[2];
  EXPECT_EQ(curve->rows(), 2);
  const auto wall = Lines(dir + "/curve_wall.csv");
  ASSERT_EQ(wall.size(), 3u);
  EXPECT_EQ(wall[0], "update,collect_s,update_s,wall_s");
  EXPECT_EQ(wall[1], "1,0.2500,0.1250,12.50");
  EXPECT_EQ(wall[2], "2,0.2500,0.1250,13.00");
}

TEST(RunLogsTest, AResumedLogDropsTheRowsAfterItsCheckpoint) {
  const std::string dir = Fresh("metrics"), path = dir + "/metrics.csv";
  {
    auto metrics = std::move(MetricsLog::Open(dir)).value();
    for (int round = 0; round < 3; ++round) {
      MetricsRow row;
      row.round = round;
      row.human_seconds = 45.0 * (round + 1);
      row.env_steps = 1000 * (round + 1);
      row.wall_s = 10.0 * (round + 1);
      ASSERT_TRUE(metrics->Append(row).ok());
    }
  }
  // the checkpoint was taken after two rows
  auto metrics = std::move(MetricsLog::Open(dir, 2)).value();
  EXPECT_EQ(metrics->rows(), 2);
  MetricsRow row;
  row.round = 2;
  row.human_seconds = 135;
  row.wall_s = 31;
  ASSERT_TRUE(metrics->Append(row).ok());
  const auto lines = Lines(path);
  ASSERT_EQ(lines.size(), 4u);  // one header, rounds 0, 1, 2 once each
  EXPECT_EQ(lines[0].rfind("round,human_seconds,env_steps,oracle_return", 0), 0u);
  EXPECT_EQ(lines[2].rfind("1,90.000,2000,", 0), 0u) << lines[2];
  EXPECT_EQ(lines[3].rfind("2,135.000,0,", 0), 0u) << lines[3];
  EXPECT_EQ(Lines(dir + "/metrics_wall.csv"),
            (std::vector<std::string>{"round,wall_s", "0,10.00", "1,20.00", "2,31.00"}));
  // a checkpoint of row 0 keeps the header alone
  EXPECT_EQ(std::move(MetricsLog::Open(dir, 0)).value()->rows(), 0);
  EXPECT_EQ(Lines(path).size(), 1u);
  EXPECT_EQ(Lines(dir + "/metrics_wall.csv").size(), 1u);
}

// a row torn by a crash (no newline yet) is dropped on open, not continued by the next row
TEST(RunLogsTest, ATornLastRowIsDropped) {
  const std::string dir = Fresh("torn"), path = dir + "/log.csv";
  std::ofstream(path) << "a,b\n1,2\n3,";
  auto log = std::move(CsvLog::Open(path, "a,b")).value();
  EXPECT_EQ(log->rows(), 1);
  ASSERT_TRUE(log->Append("5,6").ok());
  EXPECT_EQ(Lines(path), (std::vector<std::string>{"a,b", "1,2", "5,6"}));
  std::ofstream(path, std::ios::trunc) << "a,";  // a torn header: the file starts again
  log = std::move(CsvLog::Open(path, "a,b")).value();
  EXPECT_EQ(log->rows(), 0);
  EXPECT_EQ(Lines(path), (std::vector<std::string>{"a,b"}));
}

}  // namespace
}  // namespace clrvis
