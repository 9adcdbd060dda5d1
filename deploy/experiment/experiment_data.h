// ExperimentData: what `clrvis tables` reads of an experiment folder (`clrvis experiment`'s
// OUT/): its results.csv, and break_even.csv, maps.csv (experiment_maps.h) and jobs.csv where it
// has them, every row checked. Plain values.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"
#include "deploy/experiment/experiment_maps.h"
#include "deploy/experiment/experiment_report.h"

namespace clrvis::cli {

struct ExperimentData {
  std::string name;  // the folder's name ("reacher-long")
  std::string env;
  std::vector<Row> rows;
  std::vector<std::vector<std::string>> break_even;  // break_even.csv, header first; or empty
  std::vector<MapRow> maps;                          // maps.csv; or empty
  struct JobTime {
    ExperimentMethod method;
    std::string host;
    double seconds = 0;
  };
  std::vector<JobTime> job_times;  // jobs.csv; or empty
  ReportProvenance made_by;        // what its report.md says made it; empty without one
};

// The folder's results.csv (every row checked: the header, a known method, numbers where
// numbers belong, one env), break_even.csv, maps.csv (checked too, and of the same env) and
// jobs.csv (checked) if it has them, and what made it from its report.md (at most 1 MiB read).
// The error names file, line and field.
StatusOr<ExperimentData> ReadExperimentData(const std::string& dir);

}  // namespace clrvis::cli
