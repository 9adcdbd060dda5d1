// The run's CSV logs: one header, a row per call, the clock in its own file, a resumed run
// that drops the rows written after its checkpoint instead of writing them twice (and refuses
// a log with fewer), a row torn by a crash dropped, and a resume killed at any moment losing
// no row.
#include "learner/run_logs.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>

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

// A log with fewer rows than its checkpoint counted lost some: refused, never continued with a
// gap.
TEST(RunLogsTest, FewerRowsThanTheCheckpointCountedIsDataLoss) {
  const std::string dir = Fresh("short"), path = dir + "/log.csv";
  std::ofstream(path) << "a,b\n1,2\n3,4\n";
  const auto log = CsvLog::Open(path, "a,b", 3);
  ASSERT_FALSE(log.ok());
  EXPECT_EQ(log.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(log.status().message().find("has 2 rows, its checkpoint counted 3"), std::string::npos)
      << log.status().ToString();
  EXPECT_EQ(Lines(path), (std::vector<std::string>{"a,b", "1,2", "3,4"}));  // left as it was
}

// A resume killed (SIGKILL) at any moment of opening its logs and writing its first rows never
// loses a row its checkpoint counted: each of many children opens a 12-row log keeping 6 rows
// and appends 3, and is killed after a delay drawn over the whole of that work; the file is
// then the old one or the kept rows with some of the new ones, and the next resume keeps
// exactly the 6 rows.
TEST(RunLogsTest, AKillDuringResumeNeverLosesARow) {
  const std::string dir = Fresh("killed"), path = dir + "/log.csv";
  std::vector<std::string> old = {"a,b"};
  for (int k = 0; k < 12; ++k) old.push_back(std::to_string(k) + "," + std::to_string(k * k));
  const auto write_old = [&] {
    std::ofstream out(path, std::ios::trunc);
    for (const std::string& line : old) out << line << "\n";
  };
  const auto resume = [&]() -> int {
    auto log = CsvLog::Open(path, "a,b", 6);
    if (!log.ok()) return 1;
    for (int k = 0; k < 3; ++k) {
      if (!(*log)->Append("new," + std::to_string(k)).ok()) return 1;
    }
    return (*log)->Sync().ok() ? 0 : 1;
  };
  // how long the whole of it takes here, uninterrupted
  write_old();
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(resume(), 0);
  const double took_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> delay_us(0.0, 3.0 * took_us + 200.0);
  int old_seen = 0, new_seen = 0;
  for (int trial = 0; trial < 200; ++trial) {
    write_old();
    const useconds_t delay = static_cast<useconds_t>(delay_us(rng));
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) _exit(resume());
    usleep(delay);
    kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    if (WIFEXITED(status)) {
      ASSERT_EQ(WEXITSTATUS(status), 0);
    }
    const std::vector<std::string> lines = Lines(path);
    ASSERT_GE(lines.size(), 7u) << "trial " << trial << ": rows lost";
    for (size_t k = 0; k < 7; ++k) ASSERT_EQ(lines[k], old[k]) << "trial " << trial;
    (lines == old ? old_seen : new_seen) += 1;
    if (lines != old) {
      for (size_t k = 7; k < lines.size(); ++k) {
        ASSERT_EQ(lines[k].rfind("new,", 0), 0u) << "trial " << trial << ": " << lines[k];
      }
    }
    auto again = CsvLog::Open(path, "a,b", 6);
    ASSERT_TRUE(again.ok()) << "trial " << trial << ": " << again.status().ToString();
    EXPECT_EQ((*again)->rows(), 6);
    again->reset();
    EXPECT_EQ(Lines(path), std::vector<std::string>(old.begin(), old.begin() + 7));
  }
  // which moments the kills hit depends on the machine; both ends are the usual outcome
  std::printf("kills before the replace: %d, after it: %d (the whole took %.0f us)\n", old_seen,
              new_seen, took_us);
}

}  // namespace
}  // namespace clrvis
