#include "tests/support/reference_run.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>

#include "tests/support/processes.h"

namespace clrvis::testing {

using namespace std::chrono_literals;

ReferenceRun CachedRun(const std::string& name, const std::string& config,
                       const std::string& args) {
  const std::string clrvis = BuiltProgram("deploy/clrvis");
  struct stat st {};
  stat(clrvis.c_str(), &st);
  const std::string dir = ::testing::TempDir() + "/clrvis_reference_" + name + "_" +
                          std::to_string(static_cast<long long>(st.st_mtime)) + "_" +
                          std::to_string(std::hash<std::string>()(config + "\n" + args) % 100000);
  std::system(("mkdir -p " + dir).c_str());
  const int lock = open((dir + "/.lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  flock(lock, LOCK_EX);
  if (access((dir + "/seconds").c_str(), F_OK) != 0) {
    std::ofstream(dir + "/config.yaml") << config;
    std::system(("rm -rf " + dir + "/run").c_str());
    const auto start = std::chrono::steady_clock::now();
    auto run = StartProcess({"/bin/sh", "-c",
                             clrvis + " run " + dir + "/config.yaml --out " + dir +
                                 "/run --domain " + std::to_string(UniqueDomainId() + 42) +
                                 " --partition reference" + std::to_string(getpid()) +
                                 " --no-dashboard " + args + " > " + dir + "/run.log 2>&1"});
    EXPECT_TRUE(run.has_value());
    const bool finished = run.has_value() && run->Wait(900s) == std::optional<int>(0);
    EXPECT_TRUE(finished) << ReadFile(dir + "/run.log");
    if (finished) {
      std::ofstream(dir + "/seconds")
          << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
          << "\n";
    }
  }
  flock(lock, LOCK_UN);
  close(lock);
  ReferenceRun r;
  r.dir = dir + "/run";
  r.ok = access((dir + "/seconds").c_str(), F_OK) == 0;
  if (r.ok) r.seconds = std::stod(ReadFile(dir + "/seconds"));
  return r;
}

}  // namespace clrvis::testing
