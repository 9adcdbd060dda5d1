#include "learner/run_logs.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/files.h"

namespace clrvis {

StatusOr<std::unique_ptr<CsvLog>> CsvLog::Open(const std::string& path, const char* header,
                                               int64_t keep_rows) {
  // what is there: the header, then the rows to keep; a last line without its newline was
  // torn by a crash while it was written, and is dropped
  std::vector<std::string> lines;
  bool torn = false;
  {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const std::string all = text.str();
    size_t begin = 0;
    for (size_t end; (end = all.find('\n', begin)) != std::string::npos; begin = end + 1) {
      lines.push_back(all.substr(begin, end - begin));
    }
    torn = begin < all.size();
  }
  const bool has_header = !lines.empty();
  const int64_t rows_there = has_header ? static_cast<int64_t>(lines.size()) - 1 : 0;
  if (keep_rows > rows_there) {
    return DataLoss("'" + path + "' has " + std::to_string(rows_there) +
                    " rows, its checkpoint counted " + std::to_string(keep_rows) +
                    ": rows written before the checkpoint are gone");
  }
  const int64_t rows = keep_rows < 0 ? rows_there : keep_rows;
  if (rows < rows_there || torn) {
    // replaced whole (tmp, fsync, rename): a kill now leaves the old file or the new one
    std::string kept;
    for (int64_t k = 0; has_header && k <= rows; ++k) kept += lines[static_cast<size_t>(k)] + "\n";
    CLRVIS_RETURN_IF_ERROR(ReplaceFile(path, kept));
  }
  const bool existed = PathExists(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return IoError("cannot write '" + path + "': " + std::strerror(errno));
  std::unique_ptr<CsvLog> log(new CsvLog(path, rows, fd));
  if (!existed) CLRVIS_RETURN_IF_ERROR(SyncParentDirectory(path));
  if (!has_header) {
    const std::string line = std::string(header) + "\n";
    CLRVIS_RETURN_IF_ERROR(WriteAll(fd, line.data(), line.size(), path));
  }
  return log;
}

CsvLog::~CsvLog() { ::close(fd_); }

Status CsvLog::Append(const std::string& row) {
  const std::string line = row + "\n";
  CLRVIS_RETURN_IF_ERROR(WriteAll(fd_, line.data(), line.size(), path_));
  ++rows_;
  return Status::Ok();
}

Status CsvLog::Sync() {
  if (::fdatasync(fd_) != 0) return IoError("cannot sync '" + path_ + "': " + std::strerror(errno));
  return Status::Ok();
}

StatusOr<std::unique_ptr<CurveLog>> CurveLog::Open(const std::string& dir, int64_t keep_rows) {
  CLRVIS_ASSIGN_OR_RETURN(
      auto csv, CsvLog::Open(dir + "/curve.csv",
                             "update,env_steps,round,episodes,oracle_return,learned_return,"
                             "learning_rate,pg_loss,v_loss,entropy,approx_kl,clip_fraction,"
                             "explained_variance,grad_norm",
                             keep_rows));
  CLRVIS_ASSIGN_OR_RETURN(auto wall, CsvLog::Open(dir + "/curve_wall.csv",
                                                  "update,collect_s,update_s,wall_s", keep_rows));
  return std::unique_ptr<CurveLog>(new CurveLog(std::move(csv), std::move(wall)));
}

Status CurveLog::Append(const UpdateLog& log, int round, double wall_s) {
  double oracle = 0, learned = 0;
  for (const EpisodeRecord& e : log.episodes) {
    oracle += e.oracle_return;
    learned += e.train_return;
  }
  const size_t n = log.episodes.size();
  const UpdateStats& st = log.stats;
  char row[512];
  std::snprintf(
      row, sizeof(row), "%lld,%lld,%d,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g",
      static_cast<long long>(log.update), static_cast<long long>(log.global_step), round, n,
      n ? oracle / n : NAN, n ? learned / n : NAN, st.learning_rate, st.pg_loss, st.v_loss,
      st.entropy, st.approx_kl, st.clip_fraction, st.explained_variance, st.grad_norm);
  CLRVIS_RETURN_IF_ERROR(csv_->Append(row));
  std::snprintf(row, sizeof(row), "%lld,%.4f,%.4f,%.2f", static_cast<long long>(log.update),
                log.collect_seconds, log.update_seconds, wall_s);
  return wall_->Append(row);
}

Status CurveLog::Sync() {
  CLRVIS_RETURN_IF_ERROR(csv_->Sync());
  return wall_->Sync();
}

StatusOr<std::unique_ptr<MetricsLog>> MetricsLog::Open(const std::string& dir, int64_t keep_rows) {
  CLRVIS_ASSIGN_OR_RETURN(auto csv,
                          CsvLog::Open(dir + "/metrics.csv",
                                       "round,human_seconds,env_steps,oracle_return,episodes,"
                                       "rankings,comparison_sets,states,agreement,agreement_top,"
                                       "heldout_agreement,heldout_agreement_top",
                                       keep_rows));
  CLRVIS_ASSIGN_OR_RETURN(auto wall,
                          CsvLog::Open(dir + "/metrics_wall.csv", "round,wall_s", keep_rows));
  return std::unique_ptr<MetricsLog>(new MetricsLog(std::move(csv), std::move(wall)));
}

Status MetricsLog::Append(const MetricsRow& r) {
  char row[512];
  std::snprintf(row, sizeof(row), "%d,%.3f,%lld,%.6g,%zu,%zu,%zu,%zu,%.4f,%.4f,%.4f,%.4f", r.round,
                r.human_seconds, static_cast<long long>(r.env_steps), r.oracle_return, r.episodes,
                r.rankings, r.comparison_sets, r.states, r.agreement, r.agreement_top,
                r.heldout_agreement, r.heldout_agreement_top);
  CLRVIS_RETURN_IF_ERROR(csv_->Append(row));
  std::snprintf(row, sizeof(row), "%d,%.2f", r.round, r.wall_s);
  return wall_->Append(row);
}

Status MetricsLog::Sync() {
  CLRVIS_RETURN_IF_ERROR(csv_->Sync());
  return wall_->Sync();
}

}  // namespace clrvis
