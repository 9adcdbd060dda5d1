// Subprocess: starts a program as a real child process (fork + exec), captures nothing, and
// can wait for it with a timeout, signal it or kill it. The destructor kills a child that is
// still running, so a failing test never leaves processes behind. For multi-process tests.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace clrvis::testing {

class Subprocess {
 public:
  // argv[0] is the program path. Extra environment entries ("K=V") are added to ours.
  static std::optional<Subprocess> Start(const std::vector<std::string>& argv,
                                         const std::vector<std::string>& extra_env = {});
  Subprocess(Subprocess&& other) noexcept;
  Subprocess& operator=(Subprocess&&) = delete;
  Subprocess(const Subprocess&) = delete;
  ~Subprocess();

  // The exit code, or 128 + signal if it died of one; nullopt if still running at `timeout`.
  std::optional<int> Wait(std::chrono::milliseconds timeout);
  void Signal(int signal);
  pid_t pid() const { return pid_; }

 private:
  explicit Subprocess(pid_t pid) : pid_(pid) {}
  pid_t pid_ = -1;
  bool reaped_ = false;
};

// A DDS domain id unlikely to collide with another test running at the same time, and a
// partition name that cannot: tests give both to every participant they make.
int UniqueDomainId();
const std::string& UniquePartition();

// The whole file as text ("" if it cannot be read).
std::string ReadFile(const std::string& path);

// Path of a program built next to the tests ("tests/dds_peer").
std::string BuiltProgram(const std::string& relative);

// `clrvis ARGS` (ARGS split by the shell), its stdout and stderr appended to `log`.
std::optional<Subprocess> StartClrvis(const std::string& args, const std::string& log);

// The top-level `sections` (e.g. {"env", "ppo"}) of the shipped deploy/configs/ENV.yaml, as
// YAML text: tests write their own learner, actors, ... sections after it.
std::string ShippedConfigSections(const std::string& env, const std::vector<std::string>& sections);

}  // namespace clrvis::testing
