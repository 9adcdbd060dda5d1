#include "deploy/experiment/job_scheduler.h"

#include <signal.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <thread>

#include "core/files.h"
#include "core/host_name.h"
#include "deploy/experiment/job_folder.h"

namespace clrvis::cli {

JobScheduler::JobScheduler(std::vector<JobSpec> jobs, int parallel, Launch launch,
                           Progress progress)
    : specs_(std::move(jobs)),
      parallel_(parallel),
      launch_(std::move(launch)),
      progress_(std::move(progress)),
      state_(specs_.size(), State::kPending),
      process_(specs_.size()),
      started_(specs_.size()),
      start_fraction_(specs_.size(), 0.0) {
  for (size_t j = 0; j < specs_.size(); ++j) {
    if (!specs_[j].finished()) continue;
    state_[j] = State::kDone;
    const auto done = ReadDone(specs_[j]);
    if (done.ok() && *done && (*done)->seconds > 0) {
      durations_[specs_[j].method].push_back((*done)->seconds);
    }
  }
}

int JobScheduler::count(State state) const {
  int n = 0;
  for (State s : state_) n += s == state;
  return n;
}

double JobScheduler::JobSeconds() const {
  double total = 0;
  for (const JobSpec& j : specs_) {
    const auto done = ReadDone(j);
    if (done.ok() && *done) total += (*done)->seconds;
  }
  return total;
}

void JobScheduler::Reap() {
  for (size_t j = 0; j < specs_.size(); ++j) {
    if (state_[j] != State::kRunning) continue;
    std::optional<int> status = process_[j].Poll();
    if (!status) continue;
    --running_;
    const double seconds = std::chrono::duration<double>(Clock::now() - started_[j]).count();
    // a job's runner (deploy/experiment/job_runner.h) marks it done; another command that
    // exits 0 is marked done here
    if (*status == 0 && !specs_[j].finished()) {
      const Status marked = MarkDone(specs_[j], {seconds, HostName(), JobBuild::Of(ThisBuild())});
      if (!marked.ok()) {
        std::fprintf(stderr, "experiment: %s\n", marked.ToString().c_str());
        *status = 1;
      }
    }
    if (*status == 0) {
      state_[j] = State::kDone;
      durations_[specs_[j].method].push_back(seconds);
      std::printf("experiment: %s done in %.0f s\n", specs_[j].name.c_str(), seconds);
    } else {
      state_[j] = State::kFailed;
      std::printf("experiment: %s failed (%s); its log: %s/job.log\n", specs_[j].name.c_str(),
                  DescribeExit(*status).c_str(), specs_[j].dir.c_str());
    }
    std::fflush(stdout);
  }
}

Status JobScheduler::StartPending() {
  for (size_t j = 0; j < specs_.size() && running_ < parallel_; ++j) {
    if (state_[j] != State::kPending) continue;
    CLRVIS_RETURN_IF_ERROR(MakeDirectories(specs_[j].dir));
    CLRVIS_ASSIGN_OR_RETURN(std::vector<std::string> argv, launch_(specs_[j]));
    ChildOptions o;
    o.argv = std::move(argv);
    o.log_file = specs_[j].dir + "/job.log";
    o.cwd = ".";
    CLRVIS_ASSIGN_OR_RETURN(process_[j], ChildProcess::Start(o));
    started_[j] = Clock::now();
    start_fraction_[j] = progress_ ? progress_(specs_[j]).fraction() : 0.0;
    state_[j] = State::kRunning;
    ++running_;
  }
  return Status::Ok();
}

void JobScheduler::PrintProgress(double wall_s) const {
  std::map<ExperimentMethod, double> typical;
  for (const auto& [method, seconds] : durations_) {
    typical[method] =
        std::accumulate(seconds.begin(), seconds.end(), 0.0) / static_cast<double>(seconds.size());
  }
  std::vector<RunningJob> running;
  std::vector<ExperimentMethod> pending;
  std::string now;
  for (size_t j = 0; j < specs_.size(); ++j) {
    if (state_[j] == State::kPending) pending.push_back(specs_[j].method);
    if (state_[j] != State::kRunning) continue;
    RunningJob r{specs_[j].method};
    r.ran_s = std::chrono::duration<double>(Clock::now() - started_[j]).count();
    r.start_fraction = start_fraction_[j];
    now += " " + specs_[j].name;
    if (progress_) {
      const JobProgress p = progress_(specs_[j]);
      r.fraction = p.fraction();
      now += " (" + p.Text() + ")";
    }
    running.push_back(r);
  }
  const std::optional<double> left = SecondsLeft(running, pending, typical, parallel_);
  const std::string eta =
      left ? std::to_string(std::lround(*left)) + " s" : "once each method has progressed";
  std::printf("[%6.0f s] %d/%zu done, %d pending, running:%s · ETA %s\n", wall_s,
              count(State::kDone), specs_.size(), count(State::kPending), now.c_str(), eta.c_str());
  std::fflush(stdout);
}

Status JobScheduler::Run(const std::atomic<bool>* interrupted, double status_every_s) {
  const Clock::time_point start = Clock::now();
  Clock::time_point last_status = start;
  while (!(interrupted != nullptr && interrupted->load())) {
    Reap();
    CLRVIS_RETURN_IF_ERROR(StartPending());
    if (running_ == 0) return Status::Ok();
    if (Clock::now() - last_status >= std::chrono::duration<double>(status_every_s)) {
      last_status = Clock::now();
      PrintProgress(std::chrono::duration<double>(last_status - start).count());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (size_t j = 0; j < specs_.size(); ++j) {
    if (state_[j] == State::kRunning) process_[j].Signal(SIGINT);
  }
  for (size_t j = 0; j < specs_.size(); ++j) {
    if (state_[j] == State::kRunning) process_[j].Wait(std::chrono::seconds(60));
  }
  return Cancelled("interrupted");
}

}  // namespace clrvis::cli
