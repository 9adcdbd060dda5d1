// Small filesystem helpers with Status errors.
#pragma once

#include <string>

#include "core/status.h"

namespace clrvis {

// mkdir -p: creates `path` and its missing parents (mode 0755).
Status MakeDirectories(const std::string& path);

}  // namespace clrvis
