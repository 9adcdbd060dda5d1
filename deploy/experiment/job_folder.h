// A job's folder OUT/jobs/NAME as whoever runs the job leaves it: this machine's scheduler, or
// a line of the experiment's plan run by GNU parallel or a Slurm array task on another host of
// a shared folder (deploy/experiment/plan_record.h). The job writes only inside it. DONE,
// written last and durably (core/files.h ReplaceFile: a complete folder, or none), says it is
// finished: the seconds it took, the host and the build that ran it; without DONE a folder is
// unfinished whatever else it holds, and whoever runs the job next goes on from its checkpoint.
// One runner at a time: JobLock is core/folder_lock.h's flock on NAME/.lock (on NFS, Linux
// emulates it by a byte-range lock the server keeps; a runner that dies loses it), held for
// the job's whole run.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "core/build_info.h"
#include "core/folder_lock.h"
#include "core/status.h"
#include "deploy/experiment/experiment_plan.h"

namespace clrvis::cli {

// What of a build the experiment's results depend on (core/build_info.h): its commit and flavour,
// and its binary when the commit is not clean (another build of a "-dirty" commit may compute
// other bytes).
struct JobBuild {
  std::string commit, flavour, binary;
  static JobBuild Of(const BuildInfo& build);
  bool SameResultsAs(const JobBuild& other) const;
  std::string Describe() const;  // "commit C (binary B)"
  // what decides the results: "commit C, F" (F the flavour), and "binary B" for a -dirty commit
  std::string ResultsName() const;
};

// Whether `name` can stand for a build where one is read back (a report.md's, a human-time
// folder's build.txt) and shown in a table's cell: one line of 1 to 1000 characters, no '|'.
bool IsBuildName(const std::string& name);

struct JobDone {
  double seconds = 0;
  std::string host;
  JobBuild build;
};

// The job's DONE, or nullopt while it is unfinished; an error names a DONE that cannot be read
// (a DONE of a build before the experiment's plan, a bare number, has no build: an error too).
StatusOr<std::optional<JobDone>> ReadDone(const JobSpec& job);
// Writes DONE (durably, atomically): the job is finished.
Status MarkDone(const JobSpec& job, const JobDone& done);

// OK when the finished job's folder holds what its results are read from (its run's metrics);
// else the error that names what is missing.
Status CheckJobComplete(const JobSpec& job);

// The job's lock, or FailedPrecondition naming the runner that holds it.
StatusOr<std::unique_ptr<FolderLock>> LockJob(const JobSpec& job);

}  // namespace clrvis::cli
