#include "tests/support/processes.h"

#include <dirent.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

namespace clrvis::testing {

std::optional<ChildProcess> StartProcess(const std::vector<std::string>& argv,
                                         const std::vector<std::string>& extra_env) {
  ChildOptions o;
  o.argv = argv;
  o.extra_env = extra_env;
  auto child = ChildProcess::Start(o);
  if (!child.ok()) return std::nullopt;
  return std::move(*child);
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

std::optional<ChildProcess> StartClrvis(const std::string& args, const std::string& log) {
  return StartProcess(
      {"/bin/sh", "-c",
       "exec " + BuiltProgram("deploy/clrvis") + " " + args + " >> " + log + " 2>&1"});
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string ShippedConfigSections(const std::string& env,
                                  const std::vector<std::string>& sections) {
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

std::vector<std::string> ReadLines(const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

ChildProcess StartRun(const std::string& args, const std::string& log) {
  auto p =
      StartClrvis("run " + args + " --partition " + UniquePartition() + " --status-every 1", log);
  if (!p) {
    std::fprintf(stderr, "cannot start clrvis run %s\n", args.c_str());
    std::abort();
  }
  return std::move(*p);
}

std::string ShortRunConfig(const ShortRun& run) {
  std::ostringstream out;
  out << ShippedConfigSections("reacher", {"env", "ppo"})
      << "learner: {feedback_interval: " << run.interval << ", rounds: " << run.rounds
      << ", states_per_round: " << run.states
      << (run.feedback_deadline_s > 0
              ? ", feedback_deadline_s: " + std::to_string(run.feedback_deadline_s)
              : std::string())
      << "}\n"
      << "actors: {count: " << run.actors << "}\n"
      << "reward_model: {initial_steps: 200, steps_per_round: 100}\n"
      << "embedder: {min_frames: 100, encoder: {steps: 10}}\n"
      << "labeler: " << run.labeler << "\n"
      << "dds: {domain_id: " << run.domain << "}\n";
  return out.str();
}

std::string TinyExperiment(const std::string& name, int rounds) {
  const std::string base = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
  std::system(("rm -rf " + base + " && mkdir -p " + base).c_str());
  ShortRun run;
  run.rounds = rounds;
  run.interval = 5120;
  run.domain = UniqueDomainId();
  std::ofstream(base + "/reacher.yaml") << ShortRunConfig(run);
  return base;
}

std::vector<pid_t> FindProcesses(const std::vector<std::string>& words) {
  std::vector<pid_t> pids;
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return pids;
  while (dirent* e = readdir(proc)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0 || pid == getpid()) continue;
    std::string cmdline = ReadFile("/proc/" + std::string(e->d_name) + "/cmdline");
    for (char& c : cmdline) {
      if (c == '\0') c = ' ';
    }
    bool all = !cmdline.empty();
    for (const auto& w : words) all = all && cmdline.find(w) != std::string::npos;
    if (all) pids.push_back(pid);
  }
  closedir(proc);
  return pids;
}

bool WaitForLog(const std::string& log, const std::string& text, std::chrono::seconds within) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (ReadFile(log).find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

std::string RunIdOf(const std::string& run_dir) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (std::chrono::steady_clock::now() < deadline) {
    const auto launch = nlohmann::json::parse(ReadFile(run_dir + "/launch.json"), nullptr, false);
    if (launch.is_object() && launch.contains("run_id") && launch["run_id"].is_string()) {
      return launch["run_id"].get<std::string>();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return "";
}

}  // namespace clrvis::testing
