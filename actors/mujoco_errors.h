// MuJoCo error and warning handling. MuJoCo 2.2's default error handler prints and exits the
// process; InstallMujocoHandlers() replaces it with one that throws MujocoError (as MuJoCo's
// own Python bindings do), and GuardMujoco() turns that into a Status at the API boundary of
// every function here that calls into MuJoCo. Warnings are counted per thread and the last
// text is kept, so a caller can turn a warning during a step into a Status.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

#include "core/status.h"

namespace clrvis {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Idempotent and thread-safe; every Env and Renderer calls it.
void InstallMujocoHandlers();

// The last MuJoCo warning text seen on this thread, and how many there were.
const std::string& LastMujocoWarning();
long MujocoWarningCount();

// Runs fn(); a MujocoError it throws becomes Internal("<what>: MuJoCo error: <text>").
// `what` is only turned into a string on error, so this is free on a per-step path.
template <typename Fn>
Status GuardMujoco(const char* what, Fn&& fn) {
  try {
    return std::forward<Fn>(fn)();
  } catch (const MujocoError& e) {
    return Internal(std::string(what) + ": MuJoCo error: " + e.what());
  }
}

}  // namespace clrvis
