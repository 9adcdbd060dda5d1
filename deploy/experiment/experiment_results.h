// What `clrvis experiment` collects from its finished jobs and writes for the figures and the
// report:
//   results.csv      tidy: method, env, seed, round, human_seconds, env_steps, oracle_return,
//                    heldout_agreement, heldout_agreement_top (one row per job and round, and
//                    for a feedback method one at x = 0, round -1: 0 s, 0 steps, the return of
//                    its first rollout, the initial policy's; the oracle's per update, thinned
//                    to at most 200)
//   summary.csv      mean and standard error over seeds, per method and round
//   oracle_line.csv  the oracle's final mean return across the human-seconds axis (from x = 0,
//                    or on a log axis from the first feedback point)
//   methods.txt      the feedback methods in the figures' order
//   seeds.csv        every run's curve, for the figures' thin per-seed lines
//   (and maps.csv: deploy/experiment/experiment_maps.h)
// A job's rows come from its run's metrics.csv and the first row of its curve.csv
// (learner/run_logs.h) or, for the oracle, its curve.csv; a malformed row is reported and the job's
// rows are left out.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/status.h"
#include "deploy/experiment/experiment_plan.h"
#include "deploy/experiment/experiment_report.h"

namespace clrvis::cli {

std::vector<Row> ReadJobRows(const JobSpec& job);

// The number of rows of a CSV file without its header (rounds a job has done so far).
size_t CsvRows(const std::string& path);

// The headers of results.csv and of jobs.csv (each finished job's seconds and host:
// deploy/cli/experiment_outputs.h), as written and as `clrvis tables` reads them back
// (experiment_data.h).
constexpr const char* kResultsCsvHeader =
    "method,env,seed,round,human_seconds,env_steps,oracle_return,heldout_agreement,"
    "heldout_agreement_top";
constexpr const char* kJobsCsvHeader = "job,method,seed,host,seconds";

Status WriteResults(const std::string& dir, const std::string& env, const std::vector<Row>& rows);
Status WriteSummary(const std::string& dir, const Summary& summary);
// oracle_line.csv, methods.txt and seeds.csv (every run's curve: method, seed, round,
// human_seconds, env_steps, oracle_return; a blank line after each run, for gnuplot)
Status WriteFigureInputs(const std::string& dir, const std::vector<Row>& rows,
                         const Summary& summary, bool from_zero);

}  // namespace clrvis::cli
