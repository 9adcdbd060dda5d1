// What `clrvis experiment` writes from its finished jobs, whoever ran them (this machine's
// scheduler, GNU parallel, a Slurm array: `--collect`): results.csv, summary.csv, report.md and
// the figures, which depend on the jobs' results alone (the same bytes however the jobs were
// run), and jobs.csv (each job's seconds and host, which do not). (cmd_experiment.cc)
#pragma once

#include <string>
#include <vector>

#include "deploy/experiment/experiment_plan.h"
#include "deploy/experiment/job_folder.h"

namespace clrvis::cli {

struct ExperimentOutputs {
  ExperimentPlanOptions plan;
  std::string plan_digest;
  JobBuild build;  // the plan's, which every finished job's DONE matches
  RunConfig base;
  std::vector<JobSpec> jobs;  // the finished ones are read
  bool figures = true;
};

// The error names what could not be written; nothing is half-written by a job's bad folder
// (its rows are read before anything is written).
Status WriteExperimentOutputs(const ExperimentOutputs& e);

}  // namespace clrvis::cli
