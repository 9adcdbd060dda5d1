// How far an experiment's running job is, and how long the experiment still needs.
//
// A job's progress is its env steps (the last row of RUN/curve.csv, written by the learner
// and by `clrvis oracle` after every PPO update) out of rounds * feedback_interval, and, for
// a feedback method, its rounds done (rows of RUN/metrics.csv). The estimate of the seconds
// left takes each running job's rate since this invocation started it (a resumed job's earlier
// steps do not count as fast ones), a pending job the typical duration of its method (finished
// jobs, else the running ones' projected totals); it is unknown until every method it needs
// has one of them, and never 0 s while a job is unfinished.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "deploy/experiment/experiment_plan.h"

namespace clrvis::cli {

struct JobProgress {
  int rounds_done = -1;  // -1: not a feedback method
  int rounds = 0;
  int64_t env_steps = 0;
  int64_t total_env_steps = 0;
  double fraction() const;   // env_steps / total_env_steps in [0, 1]; 0 without a total
  std::string Text() const;  // "4/8 rounds, 1.0M/2.0M steps"
};

// Reads the job's run folder; a missing or unreadable file counts as no progress.
JobProgress ReadJobProgress(const JobSpec& job, int64_t steps_per_round);

struct RunningJob {
  ExperimentMethod method;
  double ran_s = 0;           // since this invocation started it
  double start_fraction = 0;  // its progress then
  double fraction = 0;        // its progress now
};

// Seconds until every job is done with `parallel` at a time; nullopt while unknown.
// `typical_s`: mean seconds of the finished jobs of each method.
std::optional<double> SecondsLeft(const std::vector<RunningJob>& running,
                                  const std::vector<ExperimentMethod>& pending,
                                  const std::map<ExperimentMethod, double>& typical_s,
                                  int parallel);

}  // namespace clrvis::cli
