// A run of a config all on this host, made once per build of clrvis and shared: the reference
// that a test's disturbed or spread run of the same config must match byte for byte. Every
// test of the build (in any process of the suite) asking for the same config gets the same
// folder; an flock keeps two from making it at once. Not thread-safe within a process.
#pragma once

#include <string>

namespace clrvis::testing {

struct ReferenceRun {
  std::string dir;     // the run folder
  double seconds = 0;  // how long `clrvis run` took to make it
  bool ok = false;     // the run finished (exit 0); otherwise the test failed already
};

// `clrvis run` of `config` (the file's text) with `args` (e.g. "--actors 4"), under
// TempDir()/clrvis_reference_NAME_<binary's mtime>_<config's hash>.
ReferenceRun CachedRun(const std::string& name, const std::string& config,
                       const std::string& args = "");

}  // namespace clrvis::testing
