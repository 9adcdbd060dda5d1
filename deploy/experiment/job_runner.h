// RunJob: runs one job of an experiment's plan to its end, here: what a line of the plan does
// (deploy/experiment/plan_record.h), on whichever host runs it, and what this machine's
// scheduler has each of its jobs do. It takes the job's lock (deploy/experiment/job_folder.h),
// runs the job's command (deploy/experiment/experiment_plan.h CommandOf: from the job's
// checkpoint if it has one, else from an emptied run folder) with its output appended to
// JOB/job.log, and on exit 0 marks the job done with its seconds, this host and this build.
// A job already done is not run again. `*interrupted` (Ctrl-C, Slurm's scancel: SIGTERM) stops
// the job with SIGINT, so it keeps its checkpoint, and returns Cancelled.
#pragma once

#include <atomic>
#include <string>

#include "deploy/experiment/job_folder.h"
#include "deploy/experiment/plan_record.h"

namespace clrvis::cli {

struct JobRunOptions {
  std::string clrvis;  // the binary whose commands the job runs
  const std::atomic<bool>* interrupted = nullptr;
};

// The job's DONE: written now, or found (then `*ran` is false).
StatusOr<JobDone> RunJob(const PlanRecord& plan, const RunConfig& base, const JobSpec& job,
                         const JobRunOptions& options, bool* ran);

}  // namespace clrvis::cli
