#include "tests/support/subprocess.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <random>
#include <thread>

extern char** environ;

namespace clrvis::testing {

std::optional<Subprocess> Subprocess::Start(const std::vector<std::string>& argv,
                                            const std::vector<std::string>& extra_env) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_storage;
  for (char** e = environ; *e != nullptr; ++e) env_storage.emplace_back(*e);
  for (const auto& e : extra_env) env_storage.push_back(e);
  std::vector<char*> env;
  for (auto& e : env_storage) env.push_back(e.data());
  env.push_back(nullptr);

  const pid_t pid = fork();
  if (pid < 0) return std::nullopt;
  if (pid == 0) {
    execve(args[0], args.data(), env.data());
    _exit(127);
  }
  return Subprocess(pid);
}

Subprocess::Subprocess(Subprocess&& other) noexcept : pid_(other.pid_), reaped_(other.reaped_) {
  other.pid_ = -1;
}

Subprocess::~Subprocess() {
  if (pid_ > 0 && !reaped_) {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

std::optional<int> Subprocess::Wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      if (WIFEXITED(status)) return WEXITSTATUS(status);
      if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
      return -1;
    }
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void Subprocess::Signal(int signal) {
  if (pid_ > 0 && !reaped_) kill(pid_, signal);
}

// 10..189: room for the offsets tests add (at most +30) under the RTPS limit of 232
int UniqueDomainId() { return 10 + static_cast<int>(getpid() % 180); }

const std::string& UniquePartition() {
  static const std::string partition = [] {
    std::random_device device;
    return "test-" + std::to_string(getpid()) + "-" + std::to_string(device());
  }();
  return partition;
}

std::string BuiltProgram(const std::string& relative) {
  return std::string(CLRVIS_BINARY_DIR) + "/" + relative;
}

std::optional<Subprocess> StartClrvis(const std::string& args, const std::string& log) {
  return Subprocess::Start(
      {"/bin/sh", "-c",
       "exec " + BuiltProgram("deploy/clrvis") + " " + args + " >> " + log + " 2>&1"});
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string ShippedConfigSections(const std::string& env, const std::vector<std::string>& sections) {
  std::ifstream in(std::string(CLRVIS_SOURCE_DIR) + "/deploy/configs/" + env + ".yaml");
  std::string out;
  bool keep = false;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != ' ' && line[0] != '#') {
      const std::string key = line.substr(0, line.find(':'));
      keep = std::find(sections.begin(), sections.end(), key) != sections.end();
    }
    if (keep) out += line + "\n";
  }
  return out;
}

}  // namespace clrvis::testing
