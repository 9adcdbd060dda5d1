// Small filesystem helpers with Status errors.
#pragma once

#include <cstddef>
#include <string>

#include "core/status.h"

namespace clrvis {

// mkdir -p: creates `path` and its missing parents (mode 0755).
Status MakeDirectories(const std::string& path);

// Writes all n bytes to fd (retrying short writes and EINTR); the error names `path`.
Status WriteAll(int fd, const void* data, size_t n, const std::string& path);

}  // namespace clrvis
