// The CSV logs of a training run, one row at a time, flushed after each row. What a run
// computes and what its clock says are in separate files, so that the first can be compared
// byte for byte between runs (a repeated run gives the same curve.csv and metrics.csv; the
// wall-clock files differ):
//
//   curve.csv         one row per PPO update (the CLRVis loop's and `clrvis oracle`'s alike):
//                     update, env_steps, round, episodes, oracle_return, learned_return,
//                     learning_rate, pg_loss, v_loss, entropy, approx_kl, clip_fraction,
//                     explained_variance, grad_norm
//   curve_wall.csv    the same rows' clock: update, collect_s, update_s, wall_s
//   metrics.csv       one row per feedback round (the CLRVis loop): round, human_seconds,
//                     env_steps, oracle_return, episodes, rankings, comparison_sets, states,
//                     agreement, agreement_top, heldout_agreement, heldout_agreement_top
//   metrics_wall.csv  the same rows' clock: round, wall_s
//
// oracle_return is the mean oracle return of the episodes the row covers (the update's; the
// round's: the last eval_episodes episodes), NaN before any; `round` is 0 in `clrvis oracle`
// (no feedback); wall_s counts the run's sessions (a resumed run goes on from the last). A
// resumed run opens a log at the row count its checkpoint recorded: rows written after that
// checkpoint are dropped and written again (the file is replaced whole: a kill at any moment
// leaves the old rows or the kept ones), a header is written only to an empty file. The logs
// are synced (Sync) before a checkpoint counts their rows, so a log with fewer rows than its
// checkpoint says has lost some: DataLoss, never a log with a gap. Not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/status.h"
#include "learner/update_log.h"

namespace clrvis {

// One CSV file with a fixed header.
class CsvLog {
 public:
  // Keeps the header and the first `keep_rows` rows of an existing file (all of them if
  // negative; DataLoss if it has fewer) and appends after them.
  static StatusOr<std::unique_ptr<CsvLog>> Open(const std::string& path, const char* header,
                                                int64_t keep_rows = -1);
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;
  Status Append(const std::string& row);  // a line without its newline
  Status Sync();                          // every row appended is on disk
  int64_t rows() const { return rows_; }
  const std::string& path() const { return path_; }

 private:
  CsvLog(std::string path, int64_t rows, int fd) : path_(std::move(path)), rows_(rows), fd_(fd) {}
  std::string path_;
  int64_t rows_;
  int fd_;
};

// DIR/curve.csv and DIR/curve_wall.csv.
class CurveLog {
 public:
  static StatusOr<std::unique_ptr<CurveLog>> Open(const std::string& dir, int64_t keep_rows = -1);
  // One update: its statistics and episodes (from the log), the round and wall seconds.
  Status Append(const UpdateLog& log, int round, double wall_s);
  Status Sync();
  int64_t rows() const { return csv_->rows(); }

 private:
  CurveLog(std::unique_ptr<CsvLog> csv, std::unique_ptr<CsvLog> wall)
      : csv_(std::move(csv)), wall_(std::move(wall)) {}
  std::unique_ptr<CsvLog> csv_, wall_;
};

struct MetricsRow {
  int round = 0;
  double human_seconds = 0;
  int64_t env_steps = 0;
  double oracle_return = 0;  // mean of the last `episodes` episodes
  size_t episodes = 0;
  double wall_s = 0;  // (metrics_wall.csv)
  size_t rankings = 0, comparison_sets = 0, states = 0;
  // the reward model's agreement with the oracle on the round's states after its fit, and
  // before it (the last round's model on states it has not seen)
  double agreement = 0, agreement_top = 0, heldout_agreement = 0, heldout_agreement_top = 0;
};

// DIR/metrics.csv and DIR/metrics_wall.csv.
class MetricsLog {
 public:
  static StatusOr<std::unique_ptr<MetricsLog>> Open(const std::string& dir, int64_t keep_rows = -1);
  Status Append(const MetricsRow& row);
  Status Sync();
  int64_t rows() const { return csv_->rows(); }

 private:
  MetricsLog(std::unique_ptr<CsvLog> csv, std::unique_ptr<CsvLog> wall)
      : csv_(std::move(csv)), wall_(std::move(wall)) {}
  std::unique_ptr<CsvLog> csv_, wall_;
};

}  // namespace clrvis
