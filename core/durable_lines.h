// DurableLines: an append-only log of text lines (one JSON record a line) whose Append returns
// only once the line is on disk (fdatasync): the acknowledgement a person's label waits for.
// After a failed write the log may end in a part of a line, so every later Append fails with the
// first error. Thread-safe (the pages' HTTP threads append).
//
// ReadLogLines: the log's complete lines in order with their 1-based numbers. An unterminated
// last line (a crash while it was written: never acknowledged) is left out, and blank lines are
// skipped. The ranking log and the comparison log are made of it (core/ranking_log.h,
// core/comparison_log.h).
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "core/status.h"

namespace clrvis {

class DurableLines {
 public:
  // Opens (creates) the log for appending; a new file's directory entry is made durable too.
  static StatusOr<std::unique_ptr<DurableLines>> Open(const std::string& path,
                                                      const std::string& what);
  ~DurableLines();
  DurableLines(const DurableLines&) = delete;
  DurableLines& operator=(const DurableLines&) = delete;

  // Appends `line` and a newline, and returns once both are on disk.
  Status Append(const std::string& line);
  const std::string& path() const { return path_; }

 private:
  DurableLines(std::string path, std::string what, int fd)
      : path_(std::move(path)), what_(std::move(what)), fd_(fd) {}
  std::string path_, what_;  // what: "the ranking log", in errors
  int fd_;
  std::mutex mutex_;
  Status failed_;  // the first failed write, under mutex_
};

// The complete, non-blank lines of the log at `path` with their 1-based line numbers; a missing
// file is NotFound (`what` names it), a file over `max_bytes` an error.
StatusOr<std::vector<std::pair<int, std::string>>> ReadLogLines(const std::string& path,
                                                                const std::string& what,
                                                                size_t max_bytes = 1u << 30);

}  // namespace clrvis
