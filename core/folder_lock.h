// FolderLock: one process at a time in a folder (a run's): an flock(2) on FOLDER/.lock, held
// while the object lives and dropped by the kernel when the process ends, however it ends (a
// crash leaves no stale lock). The file says who holds it, for the error of the one refused.
#pragma once

#include <memory>
#include <string>

#include "core/status.h"

namespace clrvis {

class FolderLock {
 public:
  // The lock of `dir` (which exists), or FailedPrecondition naming its holder.
  static StatusOr<std::unique_ptr<FolderLock>> Acquire(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace clrvis
