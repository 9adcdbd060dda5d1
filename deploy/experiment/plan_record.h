// The plan of an experiment as its folder records it (OUT/plan.json), so that its jobs can run
// anywhere that sees the folder (GNU parallel over ssh, a Slurm job array on a shared
// filesystem) and be collected into the results a one-machine invocation writes:
//
//   digest   SHA-256 of the config's text and the options that shape the jobs
//            (ExperimentPlanOptions but its folder): the plan's id
//   config   the config's text (also OUT/config.yaml, which the plan's jobs run from)
//   options  those options, so `clrvis experiment --from OUT` needs nothing else
//   build    the build that planned it (deploy/experiment/job_folder.h JobBuild): a job run by
//            another is refused, so every result of the folder comes from one build
//   jobs     each job's name, method, seed and expected cost (rounds, env steps)
//
// Each line of a plan file (PlanLines) runs one job:
//   CLRVIS experiment --from OUT --plan-id DIGEST --job NAME   # seed S · METHOD · cost
// A line whose DIGEST is not the folder's (the folder planned again since) refuses to run.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"
#include "deploy/experiment/experiment_plan.h"
#include "deploy/experiment/job_folder.h"

namespace clrvis::cli {

struct PlannedJob {
  std::string name, method;
  int seed = 0, rounds = 0;
  int64_t env_steps = 0;
};

struct PlanRecord {
  std::string digest;
  std::string config_text;
  ExperimentPlanOptions options;  // options.config: the file it was planned from
  JobBuild build;
  std::string clrvis;  // the binary that planned it, which the plan's lines run
  std::vector<PlannedJob> jobs;
};

// The record of `options` (config_text: options.config's) with `jobs`, by this build.
PlanRecord MakePlanRecord(const ExperimentPlanOptions& options, const std::string& config_text,
                          const RunConfig& base, const std::vector<JobSpec>& jobs,
                          const std::string& clrvis);
// The digest of a config's text and the options that shape its jobs.
std::string PlanDigest(const ExperimentPlanOptions& options, const std::string& config_text);

// OUT/plan.json and OUT/config.yaml, durably.
Status WritePlanRecord(const std::string& out, const PlanRecord& record);
// OUT/plan.json; NotFound if the folder has none; an error names a malformed one.
StatusOr<PlanRecord> ReadPlanRecord(const std::string& out);

// One shell line per job (see above), in the plan's order.
std::vector<std::string> PlanLines(const std::string& out, const PlanRecord& record);

}  // namespace clrvis::cli
