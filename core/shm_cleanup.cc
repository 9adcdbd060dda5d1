#include "core/shm_cleanup.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <ctime>

namespace clrvis {
namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// "fastrtps_" then 16 lower-case hex digits or letters (a segment), or "fastrtps_port" then
// digits (a port); "" for anything else
std::string KindOf(const std::string& base) {
  const std::string prefix = "fastrtps_";
  if (base.compare(0, prefix.size(), prefix) != 0) return "";
  const std::string rest = base.substr(prefix.size());
  if (rest.compare(0, 4, "port") == 0 && rest.size() > 4 && rest.size() <= 9) {
    for (size_t i = 4; i < rest.size(); ++i) {
      if (!std::isdigit(static_cast<unsigned char>(rest[i]))) return "";
    }
    return "port";
  }
  if (rest.size() != 16) return "";
  for (char c : rest) {
    if (!std::isdigit(static_cast<unsigned char>(c)) &&
        !std::islower(static_cast<unsigned char>(c))) {
      return "";
    }
  }
  return "segment";
}

// whether no process holds the lock file (it is free to lock right now)
bool Unheld(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);  // drops the lock again
  return free;
}

}  // namespace

ShmCleanup CleanStaleShm(double min_age_s, const std::string& dir, ShmZombies which) {
  ShmCleanup out;
  std::vector<std::string> locks;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) {
      const std::string name = e->d_name;
      const std::string kind =
          EndsWith(name, "_el") ? KindOf(name.substr(0, name.size() - 3)) : std::string();
      if (kind == "segment" || (kind == "port" && which == ShmZombies::kSegmentsAndPorts)) {
        locks.push_back(name);
      }
    }
    ::closedir(d);
  }
  const std::time_t now = std::time(nullptr);
  for (const std::string& lock : locks) {
    const std::string base = lock.substr(0, lock.size() - 3);
    const std::string lock_path = dir + "/" + lock;
    struct stat st;
    if (::lstat(lock_path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    if (std::difftime(now, st.st_mtime) < min_age_s || !Unheld(lock_path)) {
      ++out.in_use;
      continue;
    }
    std::vector<std::string> files = {base, lock};
    if (KindOf(base) == "port") files.push_back("sem." + base + "_mutex");
    for (const std::string& f : files) {
      if (::unlink((dir + "/" + f).c_str()) == 0) out.removed.push_back(f);
    }
  }
  return out;
}

}  // namespace clrvis
