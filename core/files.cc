#include "core/files.h"

#include <sys/stat.h>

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

}  // namespace clrvis
