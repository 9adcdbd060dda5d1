// The name of the machine this process runs on (gethostname), "unknown" if it has none: what a
// participant announces, a run folder's lock and a job's DONE say of where they were made.
#pragma once

#include <string>

namespace clrvis {

std::string HostName();

}  // namespace clrvis
