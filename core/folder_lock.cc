#include "core/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "core/files.h"
#include "core/host_name.h"

namespace clrvis {

StatusOr<std::unique_ptr<FolderLock>> FolderLock::Acquire(const std::string& dir) {
  const std::string path = dir + "/.lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return IoError("cannot open '" + path + "': " + std::strerror(errno));
  std::unique_ptr<FolderLock> lock(new FolderLock(fd));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    if (error != EWOULDBLOCK) {
      return IoError("cannot lock '" + path + "': " + std::strerror(error));
    }
    char holder[256] = {};
    const ssize_t n = ::pread(fd, holder, sizeof(holder) - 1, 0);
    std::string who = n > 0 ? std::string(holder, static_cast<size_t>(n)) : "another process";
    while (!who.empty() && who.back() == '\n') who.pop_back();
    return FailedPrecondition("'" + dir + "' is in use by " + who +
                              " (one process at a time in a run folder)");
  }
  const std::time_t now = std::time(nullptr);
  char since[32] = {};
  std::strftime(since, sizeof(since), "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  const std::string who =
      "pid " + std::to_string(::getpid()) + " on " + HostName() + " since " + since + "\n";
  if (::ftruncate(fd, 0) != 0) {
    return IoError("cannot write '" + path + "': " + std::strerror(errno));
  }
  CLRVIS_RETURN_IF_ERROR(WriteAll(fd, who.data(), who.size(), path));
  return lock;
}

FolderLock::~FolderLock() { ::close(fd_); }

}  // namespace clrvis
