#include "core/durable_lines.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/files.h"

namespace clrvis {

StatusOr<std::unique_ptr<DurableLines>> DurableLines::Open(const std::string& path,
                                                           const std::string& what) {
  const bool existed = PathExists(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return IoError("cannot open " + what + " '" + path + "': " + std::strerror(errno));
  std::unique_ptr<DurableLines> log(new DurableLines(path, what, fd));
  if (!existed) CLRVIS_RETURN_IF_ERROR(SyncParentDirectory(path));
  return log;
}

DurableLines::~DurableLines() { ::close(fd_); }

Status DurableLines::Append(const std::string& line) {
  const std::string text = line + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  // after a failed write the log may end in a part of a line: nothing more goes after it
  if (!failed_.ok()) return failed_;
  Status written = WriteAll(fd_, text.data(), text.size(), path_);
  if (written.ok() && ::fdatasync(fd_) != 0) {
    written = IoError("cannot sync '" + path_ + "': " + std::strerror(errno));
  }
  if (!written.ok()) failed_ = written.WithContext(what_ + " can no longer be written");
  return written.ok() ? written : failed_;
}

StatusOr<std::vector<std::pair<int, std::string>>> ReadLogLines(const std::string& path,
                                                                const std::string& what,
                                                                size_t max_bytes) {
  if (!PathExists(path)) return NotFound("cannot read " + what + " '" + path + "'");
  CLRVIS_ASSIGN_OR_RETURN(const std::string text, ReadFileUpTo(path, max_bytes));
  std::vector<std::pair<int, std::string>> lines;
  size_t begin = 0;
  int number = 0;
  while (begin < text.size()) {
    const size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // torn tail: never acknowledged
    std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    lines.emplace_back(number, std::move(line));
  }
  return lines;
}

}  // namespace clrvis
