// Child processes of `clrvis run`: each node runs as its own process (fork + exec of this
// binary), in its own process group (a Ctrl-C in the terminal reaches only the launcher, which
// forwards it), with stdout and stderr appended to its log file, and with SIGTERM as its
// parent-death signal (a launcher killed outright does not leave nodes behind).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();  // kills a child still running

  static StatusOr<ChildProcess> Start(const std::vector<std::string>& argv,
                                      const std::string& log_file, const std::string& cwd);

  // The exit status if it has ended: the code, or 128 + signal. Never blocks.
  std::optional<int> Poll();
  // Waits up to `timeout` for it to end.
  std::optional<int> Wait(std::chrono::milliseconds timeout);
  void Signal(int signal);
  bool running() const { return pid_ > 0 && !status_.has_value(); }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// "exit code 3", "killed by signal 9 (Killed)"
std::string DescribeExit(int status);

// This program's path, to start nodes and runs with. If the binary was rebuilt while it runs,
// the kernel calls the old one "PATH (deleted)": the new one at PATH is started instead.
std::string SelfExecutable();

}  // namespace clrvis
