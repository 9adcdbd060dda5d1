#include "core/files.h"

#include <fcntl.h>
#include <ftw.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace clrvis {

Status MakeDirectories(const std::string& path) {
  std::string partial;
  for (size_t i = 0; i <= path.size(); ++i) {
    if (i == path.size() || path[i] == '/') {
      if (!partial.empty() && mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
        return IoError("cannot create directory '" + partial + "': " + std::strerror(errno));
      }
    }
    if (i < path.size()) partial += path[i];
  }
  return Status::Ok();
}

Status MakePrivateFolder(const std::string& path) {
  if (::mkdir(path.c_str(), 0700) != 0 && errno != EEXIST) {
    return IoError("cannot create folder '" + path + "': " + std::strerror(errno));
  }
  return Status::Ok();
}

Status MakeNewPrivateFolder(const std::string& path) {
  if (::mkdir(path.c_str(), 0700) != 0) {
    return errno == EEXIST
               ? AlreadyExists("'" + path + "' exists (it is never overwritten)")
               : IoError("cannot create folder '" + path + "': " + std::strerror(errno));
  }
  return Status::Ok();
}

Status WriteAll(int fd, const void* data, size_t n, const std::string& path) {
  const char* bytes = static_cast<const char*>(data);
  size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, bytes + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return IoError("cannot write '" + path + "': " + std::strerror(errno));
    done += static_cast<size_t>(w);
  }
  return Status::Ok();
}

Status ReplaceFile(const std::string& path, const void* data, size_t n, mode_t mode) {
  std::string tmp = path + ".tmp.XXXXXX";
  const int fd = ::mkostemp(tmp.data(), O_CLOEXEC);  // O_CREAT | O_EXCL, 0600
  if (fd < 0) return IoError("cannot create '" + tmp + "': " + std::strerror(errno));
  Status s = ::fchmod(fd, mode) == 0
                 ? WriteAll(fd, data, n, tmp)
                 : IoError("cannot chmod '" + tmp + "': " + std::strerror(errno));
  if (s.ok() && ::fsync(fd) != 0)
    s = IoError("cannot flush '" + tmp + "': " + std::strerror(errno));
  if (::close(fd) != 0 && s.ok()) {
    s = IoError("cannot flush '" + tmp + "': " + std::strerror(errno));
  }
  if (s.ok() && ::rename(tmp.c_str(), path.c_str()) != 0) {
    s = IoError("cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(errno));
  }
  if (!s.ok()) {
    ::unlink(tmp.c_str());
    return s;
  }
  return SyncParentDirectory(path);
}

Status SyncParentDirectory(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const std::string dir =
      slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return IoError("cannot open the folder '" + dir + "': " + std::strerror(errno));
  const bool synced = ::fsync(fd) == 0;
  const int error = errno;
  ::close(fd);
  if (!synced) return IoError("cannot sync the folder '" + dir + "': " + std::strerror(error));
  return Status::Ok();
}

Status WriteNewFile(const std::string& path, const std::string& text, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
  if (fd < 0) {
    if (errno == EEXIST) return AlreadyExists("'" + path + "' exists (it is never overwritten)");
    return IoError("cannot create '" + path + "': " + std::strerror(errno));
  }
  Status s = WriteAll(fd, text.data(), text.size(), path);
  if (s.ok() && ::fchmod(fd, mode) != 0) s = IoError("cannot chmod '" + path + "'");
  if (s.ok() && ::fsync(fd) != 0) s = IoError("cannot sync '" + path + "'");
  if (::close(fd) != 0 && s.ok()) s = IoError("cannot close '" + path + "'");
  if (!s.ok()) ::unlink(path.c_str());
  return s;
}

StatusOr<std::string> ReadFileUpTo(const std::string& path, size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return IoError("cannot open " + path + ": " + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return IoError(path + " is not a regular file");
  }
  if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    ::close(fd);
    return InvalidArgument(path + " holds " + std::to_string(st.st_size) + " bytes, more than " +
                           std::to_string(max_bytes));
  }
  std::string out;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      return IoError("cannot read " + path + ": " + std::strerror(e));
    }
    if (n == 0) break;
    out.append(buffer, static_cast<size_t>(n));
    if (out.size() > max_bytes) {
      ::close(fd);
      return InvalidArgument(path + " grew past " + std::to_string(max_bytes) + " bytes");
    }
  }
  ::close(fd);
  return out;
}

bool PathExists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

Status RemoveTree(const std::string& path) {
  if (!PathExists(path)) return Status::Ok();
  const auto remove = [](const char* p, const struct stat*, int, struct FTW*) {
    return ::remove(p) == 0 ? 0 : errno;
  };
  if (const int e = ::nftw(path.c_str(), remove, 16, FTW_DEPTH | FTW_PHYS); e != 0) {
    return IoError("cannot remove '" + path + "': " + std::strerror(e > 0 ? e : errno));
  }
  return Status::Ok();
}

std::string Absolute(const std::string& path) {
  if (!path.empty() && path[0] == '/') return path;
  char cwd[4096];
  return std::string(::getcwd(cwd, sizeof(cwd)) ? cwd : ".") + "/" + path;
}

std::string LastPathPart(const std::string& path) {
  const std::string trimmed = path.substr(0, path.find_last_not_of('/') + 1);
  return trimmed.substr(trimmed.find_last_of('/') + 1);
}

std::string ParentFolder(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace clrvis
