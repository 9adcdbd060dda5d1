// ChildProcess: a program started as a child process (fork + exec), the one way this project
// starts processes: `clrvis run` its nodes, `clrvis experiment` its jobs, the tests the nodes
// they test. The child runs in its own process group (a Ctrl-C in the terminal reaches only
// the parent, which forwards it), with SIGTERM as its parent-death signal (a parent killed
// outright leaves no child behind), stdout and stderr appended to a log file if one is given,
// and extra environment entries added to the parent's. The destructor kills a child that is
// still running. Not thread-safe.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

struct ChildOptions {
  std::vector<std::string> argv;       // argv[0] is the program's path
  std::string log_file;                // stdout and stderr appended here; empty: inherited
  std::string cwd;                     // empty: the parent's
  std::vector<std::string> extra_env;  // "NAME=VALUE" entries added to the parent's
};

class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();  // kills a child still running

  static StatusOr<ChildProcess> Start(const ChildOptions& options);

  // The exit status if it has ended: the code, or 128 + signal. Never blocks.
  std::optional<int> Poll();
  // Waits up to `timeout` for it to end.
  std::optional<int> Wait(std::chrono::milliseconds timeout);
  void Signal(int signal);
  bool running() const { return pid_ > 0 && !status_.has_value(); }
  pid_t pid() const { return pid_; }

 private:
  void Kill();

  pid_t pid_ = -1;
  std::optional<int> status_;
};

// "exit code 3", "killed by signal 9 (Killed)"
std::string DescribeExit(int status);

// This program's path, to start nodes and runs with. If the binary was rebuilt while it runs,
// the kernel calls the old one "PATH (deleted)": the new one at PATH is started instead.
std::string SelfExecutable();

}  // namespace clrvis
