// What the multi-process tests share: starting programs as real child processes (the
// project's ChildProcess, core/child_process.h), DDS domains and partitions no other test uses,
// the paths of built programs and shipped configs, reading files whole.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "core/child_process.h"

namespace clrvis::testing {

// `argv` as a child process with its output inherited (nullopt if it cannot be started).
// Extra environment entries ("K=V") are added to ours.
std::optional<ChildProcess> StartProcess(const std::vector<std::string>& argv,
                                         const std::vector<std::string>& extra_env = {});

// A DDS domain id unlikely to collide with another test running at the same time, and a
// partition name that cannot: tests give both to every participant they make.
int UniqueDomainId();
const std::string& UniquePartition();

// The whole file as text ("" if it cannot be read), and as lines (without their newlines).
std::string ReadFile(const std::string& path);
std::vector<std::string> ReadLines(const std::string& path);

// Path of a program built next to the tests ("tests/dds_peer").
std::string BuiltProgram(const std::string& relative);

// `clrvis ARGS` (ARGS split by the shell), its stdout and stderr appended to `log`.
std::optional<ChildProcess> StartClrvis(const std::string& args, const std::string& log);
// `clrvis run ARGS` on the test's partition with a status line every second, as StartClrvis;
// the whole-run tests' launcher (a failure to start it fails the test).
ChildProcess StartRun(const std::string& args, const std::string& log);

// The run id (core/dds/run_identity.h) in RUN/launch.json of a run started by `clrvis run`,
// waiting up to a minute for the file ("" if it never holds one).
std::string RunIdOf(const std::string& run_dir);

// Whether `log` holds `text` within `within` (polled every 50 ms): a process that says it is
// ready (e.g. `clrvis record`'s "record: N topics").
bool WaitForLog(const std::string& log, const std::string& text,
                std::chrono::seconds within = std::chrono::seconds(60));

// pids of this machine's processes (not this one) whose command line holds every one of `words`
std::vector<pid_t> FindProcesses(const std::vector<std::string>& words);

// The top-level `sections` (e.g. {"env", "ppo"}) of the shipped deploy/configs/ENV.yaml, as
// YAML text: tests write their own learner, actors, ... sections after it.
std::string ShippedConfigSections(const std::string& env, const std::vector<std::string>& sections);

// A short CLRVis run on Reacher, as the whole-run tests start it through `clrvis run`.
struct ShortRun {
  int rounds = 2;
  int interval = 10240;  // PPO steps a round
  int actors = 1;
  int states = 300;  // a round's
  std::string labeler = "{kind: simulated}";
  int domain = 0;
  double feedback_deadline_s = 0;  // learner.feedback_deadline_s (0: its default)
};
// Its config: the shipped env and ppo sections, then the run's learner, actors, reward_model,
// embedder, labeler and dds sections.
std::string ShortRunConfig(const ShortRun& run);

// A tiny experiment for the tests of `clrvis experiment`: a fresh folder NAME_PID under the
// test's temporary directory holding reacher.yaml, the ShortRunConfig of `rounds` rounds of
// 5120 env steps (a CLRVis or DRLHP job of it is a real run of about half a minute); the folder.
std::string TinyExperiment(const std::string& name, int rounds);

}  // namespace clrvis::testing
