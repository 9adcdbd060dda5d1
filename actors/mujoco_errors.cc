#include "actors/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <mutex>

namespace clrvis {
namespace {

thread_local std::string last_warning;
thread_local long warning_count = 0;

void ThrowOnError(const char* message) { throw MujocoError(message); }

void RecordWarning(const char* message) {
  last_warning = message;
  ++warning_count;
}

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowOnError;
    mju_user_warning = RecordWarning;
  });
}

const std::string& LastMujocoWarning() { return last_warning; }
long MujocoWarningCount() { return warning_count; }

}  // namespace clrvis
