// RUN/repeat.json: what a run of `clrvis run` needs to be repeated: the build that ran it
// (core/build_info.h), its config (RUN/config.yaml, copied when it started) and seed, its
// layout (actors.count x actors.envs: the slots its results depend on) and how many actors it
// started on this machine. Written when the run starts; a resumed run appends the build that
// resumed it when that is another binary. `clrvis run --check-repeat RUN` reads it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/build_info.h"
#include "core/status.h"

namespace clrvis::cli {

struct RunRecord {
  BuildInfo build;
  std::string config = "config.yaml";  // in the run folder
  uint64_t seed = 0;
  int actors = 1, envs = 1;             // the layout
  int local_actors = 1;                 // actor processes `clrvis run` started here
  std::vector<BuildInfo> resumed_with;  // other binaries that resumed it
};

Status WriteRunRecord(const std::string& run_dir, const RunRecord& record);
// A folder without repeat.json, or one that does not parse, is an error naming the file.
StatusOr<RunRecord> ReadRunRecord(const std::string& run_dir);

}  // namespace clrvis::cli
