// The files of deploy/ that commands need at run time, compiled into the binary
// (core/embed_files.cmake), so an installed or packaged clrvis needs no source tree:
//   configs/ENV.yaml     the shipped run configs (reacher, swimmer, half_cheetah)
//   plot_experiment.gp   `clrvis experiment`'s figures; plot_break_even.gp its break-even one
//   plot_run.gp, plot_oracle.gp  deploy/run.sh's figures
// (The DDS profile is core's: core/dds/builtin_profile.h.) Also installed under
// share/clrvis/ for people to read and copy.
#pragma once

#include <string>

namespace clrvis {

// The text of the shipped file `name`, or nullptr.
const char* ShippedFile(const std::string& name);

}  // namespace clrvis
