// JobScheduler: runs an experiment's jobs (deploy/experiment/experiment_plan.h) `parallel` at a
// time, each its own process tree (ChildProcess) with its output in JOB/job.log, and keeps their
// state: a job whose JOB/DONE exists is done and never run again; one that exits 0 is done (its
// runner wrote DONE, deploy/experiment/job_folder.h, or else the scheduler does); one that fails
// stays failed (the next invocation retries it). An
// interruption (the flag) stops the running jobs with SIGINT, so each keeps its checkpoint.
// Prints a progress line (jobs done, pending, running with their rounds and env steps, ETA as
// deploy/experiment/job_progress.h estimates it) every status_every_s. Not thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/child_process.h"
#include "deploy/experiment/experiment_plan.h"
#include "deploy/experiment/job_progress.h"

namespace clrvis::cli {

class JobScheduler {
 public:
  enum class State { kPending, kRunning, kDone, kFailed };
  // What a job runs when it starts; an error stops the scheduler.
  using Launch = std::function<StatusOr<std::vector<std::string>>(const JobSpec&)>;
  // How far a job is (for the status line and the ETA).
  using Progress = std::function<JobProgress(const JobSpec&)>;

  JobScheduler(std::vector<JobSpec> jobs, int parallel, Launch launch, Progress progress = {});

  // Until every job is done or failed, or *interrupted turns true (then the running jobs are
  // stopped and it returns Cancelled).
  Status Run(const std::atomic<bool>* interrupted, double status_every_s);

  const std::vector<JobSpec>& jobs() const { return specs_; }
  State state(size_t job) const { return state_[job]; }
  int count(State state) const;
  // Seconds every done job took, also in earlier invocations (DONE holds them).
  double JobSeconds() const;

 private:
  using Clock = std::chrono::steady_clock;
  void Reap();
  Status StartPending();
  void PrintProgress(double wall_s) const;

  std::vector<JobSpec> specs_;
  int parallel_;
  Launch launch_;
  Progress progress_;
  std::vector<State> state_;
  std::vector<ChildProcess> process_;
  std::vector<Clock::time_point> started_;
  std::vector<double> start_fraction_;                         // its progress when started
  std::map<ExperimentMethod, std::vector<double>> durations_;  // of done jobs (also earlier)
  int running_ = 0;
};

}  // namespace clrvis::cli
