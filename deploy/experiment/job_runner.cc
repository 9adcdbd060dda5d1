#include "deploy/experiment/job_runner.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "core/child_process.h"
#include "core/files.h"
#include "core/host_name.h"

namespace clrvis::cli {

StatusOr<JobDone> RunJob(const PlanRecord& plan, const RunConfig& base, const JobSpec& job,
                         const JobRunOptions& options, bool* ran) {
  *ran = false;
  const JobBuild here = JobBuild::Of(ThisBuild());
  if (!here.SameResultsAs(plan.build)) {
    return FailedPrecondition("job " + job.name + ": this build (" + here.Describe() +
                              ") is not the one the experiment was planned with (" +
                              plan.build.Describe() +
                              "): its results could differ; run the plan with that build");
  }
  CLRVIS_ASSIGN_OR_RETURN(auto lock, LockJob(job));
  CLRVIS_ASSIGN_OR_RETURN(std::optional<JobDone> done, ReadDone(job));
  if (done) return *done;  // finished by an earlier runner
  if (job.method.takes_feedback() && !PathExists(job.dir + "/config.yaml")) {
    CLRVIS_RETURN_IF_ERROR(WriteJobConfig(plan.options, base, job));
  }
  const JobCommand command = CommandOf(plan.options, base, job, options.clrvis);
  if (command.fresh) CLRVIS_RETURN_IF_ERROR(RemoveTree(job.run_dir()));
  ChildOptions child;
  child.argv = command.argv;
  child.log_file = job.dir + "/job.log";
  const auto start = std::chrono::steady_clock::now();
  CLRVIS_ASSIGN_OR_RETURN(ChildProcess process, ChildProcess::Start(child));
  std::optional<int> status;
  bool stopping = false;
  while (!(status = process.Wait(std::chrono::milliseconds(200)))) {
    if (!stopping && options.interrupted != nullptr && options.interrupted->load()) {
      process.Signal(SIGINT);  // the run keeps its checkpoint
      stopping = true;
    }
  }
  if (stopping) return Cancelled("job " + job.name + " interrupted (its checkpoint is kept)");
  if (*status != 0) {
    return Internal("job " + job.name + " failed (" + DescribeExit(*status) +
                    "); its log: " + job.dir + "/job.log");
  }
  JobDone d;
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  d.host = HostName();
  d.build = here;
  CLRVIS_RETURN_IF_ERROR(MarkDone(job, d));
  *ran = true;
  return d;
}

}  // namespace clrvis::cli
